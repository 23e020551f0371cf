# Tests of lib/experiment (ecodrive_add_test).
