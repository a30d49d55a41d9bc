# The onboard layer without a DDS participant; the job inline (and once on
# the flight process's worker thread, which has no DDS either).
mcq_test(test_onboard SOURCES test_onboard.cpp LIBS mcq_onboard mcq_flight_tuning Threads::Threads LABELS unit)
mcq_test(test_onboard_map_snapshots SOURCES test_map_snapshots.cpp LIBS mcq_onboard mcq_flight_tuning LABELS unit)
mcq_test(test_onboard_exploration_stage SOURCES test_exploration_stage.cpp LIBS mcq_onboard LABELS unit)
mcq_test(test_onboard_checkpoint SOURCES test_checkpoint.cpp LIBS mcq_onboard LABELS unit)
mcq_test(test_onboard_downlink_store SOURCES test_downlink_store.cpp LIBS mcq_onboard LABELS unit)
mcq_test(test_onboard_restart SOURCES test_restart.cpp LIBS mcq_onboard mcq_flight_tuning LABELS unit)
