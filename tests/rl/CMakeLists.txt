# Tests of lib/rl (ecodrive_add_test).
