superz_add_tests(superz::devices superz::geometry)
