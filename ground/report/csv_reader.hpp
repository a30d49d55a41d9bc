#pragma once
// Reads back the CSV files the recorder writes (RFC 4180: quoted fields may
// hold commas, quotes and line breaks), for checks on a run directory.
#include <optional>
#include <string>
#include <vector>

namespace mcq::ground {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Index of a column, nullopt if absent.
  std::optional<std::size_t> column(const std::string& name) const;
};

// Parses the text; a row shorter than the header is padded with empty fields
// (a crash may cut the last row short: what came before is kept).
CsvTable parseCsv(const std::string& text);
// Throws std::runtime_error naming the file if it cannot be read.
CsvTable readCsvFile(const std::string& path);

}  // namespace mcq::ground
