# Tests of lib/geometry (ecodrive_add_test).
