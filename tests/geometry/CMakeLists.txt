superz_add_tests(superz::geometry)
