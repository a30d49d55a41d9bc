// Prints the topic table of docs/interfaces.md from the topology
// (dds/topology.hpp); tests/idl checks the document holds exactly this.
//   mcq_topology_table [--help] [--version]
#include <iostream>

#include "dds/topology.hpp"
#include "tool/cli.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mcq_topology_table: print the topic table of docs/interfaces.md (Markdown)"};
  mcq::tool::addVersionFlag(app, "mcq_topology_table");
  if (const auto rc = mcq::tool::parseCommandLine(app, argc, argv)) return *rc;
  std::cout << mcq::dds::topology::markdownTable();
  return 0;
}
