# Tests of lib/safety (ecodrive_add_test).
