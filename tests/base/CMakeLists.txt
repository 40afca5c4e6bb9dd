superz_add_tests(superz::base)
