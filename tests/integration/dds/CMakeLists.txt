# The DDS node layer over real Fast DDS, with security (two participants in
# one process).
mcq_test(test_integration_dds SOURCES test_rejoin.cpp LIBS mcq_dds mcq_test_keys LABELS integration TIMEOUT 300)
