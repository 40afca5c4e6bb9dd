# The layering of the source tree itself (DESIGN.md §1), read from the includes.
superz_add_tests()
