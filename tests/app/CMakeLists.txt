# The `ecodrive` command line as a process: exit codes of user errors (needs the binary).
ecodrive_add_test(app_cli_tests SOURCES cli_exit_code_test.cc LIBS ecodrive_config)
add_dependencies(app_cli_tests ecodrive)
