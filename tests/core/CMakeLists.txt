# Tests of lib/core (ecodrive_add_test).
ecodrive_add_test(core_tests SOURCES binary_io_test.cc csv_line_test.cc number_format_test.cc child_process_test.cc LIBS ecodrive_core)
