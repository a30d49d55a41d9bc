#pragma once
// The IDL text of each message file of idl/ (without .idl: "mcq_mission"),
// its includes inlined, as written at build time by cmake/EmbedIdl.cmake:
// the MCAP schemas (encoding "omgidl") of the mission log. No Fast DDS here.
#include <string_view>

namespace mcq::dds {

// Empty for a name that is not one of the message files.
std::string_view idlSchemaText(std::string_view idl_file);

}  // namespace mcq::dds
