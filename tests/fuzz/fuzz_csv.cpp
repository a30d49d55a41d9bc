// The CSV reader of the ground's checks and reports (a run's telemetry.csv,
// events.csv, ...; RFC 4180): any text parses, nothing may be thrown, and
// every row is as wide as the header or wider.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_target.hpp"
#include "report/csv_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto table = mcq::ground::parseCsv(text);
    for (const auto& row : table.rows)
      if (row.size() < table.header.size()) {
        std::fprintf(stderr, "finding: a row of %zu fields under a header of %zu\n", row.size(), table.header.size());
        std::abort();
      }
  } catch (const std::exception& e) {
    mcq::fuzz::finding(e);
  }
  return 0;
}
