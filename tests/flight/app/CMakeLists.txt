mcq_test(test_flight_clock SOURCES test_clock.cpp LIBS mcq_flight_clock LABELS unit)
mcq_test(test_flight_tuning SOURCES test_flight_tuning.cpp LIBS mcq_flight_tuning LABELS unit)
