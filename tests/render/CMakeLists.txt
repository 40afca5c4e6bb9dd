superz_add_tests(superz::render superz::geometry)
