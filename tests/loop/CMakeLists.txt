# Tests of lib/loop: the step tally of hand-made steps, the one closed-loop step against the
# same step written out by hand.
ecodrive_add_test(loop_tests SOURCES step_tally_test.cc closed_loop_step_test.cc LIBS ecodrive_loop)
