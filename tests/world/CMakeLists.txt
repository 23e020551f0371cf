# Tests of lib/world (ecodrive_add_test).
