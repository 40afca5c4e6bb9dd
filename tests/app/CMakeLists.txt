superz_add_tests(superz::app)
# The CLI tests also run the superz program itself, as separate processes.
add_dependencies(app_cli_test superz)
add_dependencies(app_run_command_test superz)
