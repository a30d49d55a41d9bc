mcq_test(test_mcap_writer SOURCES test_mcap_writer.cpp LIBS mcq_mcap_writer LABELS unit)
mcq_test(test_mcap_reader SOURCES test_mcap_reader.cpp LIBS mcq_mcap_writer LABELS unit)
