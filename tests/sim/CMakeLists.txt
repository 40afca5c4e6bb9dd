superz_add_tests(superz::sim)
