// Prints the topic table of docs/interfaces.md from the topology
// (dds/topology.hpp); tests/idl checks the document holds exactly this.
#include <iostream>

#include "dds/topology.hpp"

int main() {
  std::cout << mcq::dds::topology::markdownTable();
  return 0;
}
