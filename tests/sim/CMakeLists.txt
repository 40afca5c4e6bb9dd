superz_add_tests(superz::sim)
# The CLI tests also run the superz program itself, as separate processes.
add_dependencies(sim_cli_test superz)
