# In-process scenario runs through the real `kairos` command line.
kairos_process_test(test_inprocess_runs SOURCES test_inprocess_runs.cpp LABELS inprocess TIMEOUT 300 BINS kairos)

# `kairos sweep` end to end (small sweeps), and its case runner against `kairos run`.
kairos_process_test(test_sweep_runs SOURCES test_sweep_runs.cpp LABELS inprocess TIMEOUT 300 BINS kairos LIBS kairos_sweep)
# The controller choice (--controller smc_tbg|lee) through the `kairos` command line.
kairos_process_test(test_controllers SOURCES test_controllers.cpp LABELS inprocess TIMEOUT 300 BINS kairos)
# The running catch (issue #16): drifting balloon and a lost vehicle, re-planned in process.
kairos_process_test(test_replan_runs SOURCES test_replan_runs.cpp LABELS inprocess TIMEOUT 300 BINS kairos)
# Late joiners (issue #16): catch-join.yaml, a join too late for the joiner's
# reach, and a sweep of the join time over its accepted range.
kairos_process_test(test_join_runs SOURCES test_join_runs.cpp LABELS inprocess TIMEOUT 300 BINS kairos)
