mcq_test(test_flight_clock SOURCES test_clock.cpp LIBS mcq_flight_clock LABELS unit)
