superz_add_tests(superz::devices)
