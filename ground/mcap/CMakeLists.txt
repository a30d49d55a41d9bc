# ground/mcap: the MCAP v1 writer of the mission log and its reader (replay),
# no DDS (docs/mcap.md).
mcq_library(mcq_mcap_writer SOURCES mcap_writer.cpp mcap_reader.cpp)
