# ground/mcap: the MCAP v1 writer of the mission log (docs/mcap.md), no DDS.
mcq_library(mcq_mcap_writer SOURCES mcap_writer.cpp)
