#pragma once
// Reads the flight stack's mission record (flight_log.csv) by column name, for
// integration tests that check what the flight stack itself recorded.
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcq::testing {

struct FlightLog {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<std::string>> rows;

  double num(std::size_t row, const std::string& name) const {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error("flight_log.csv has no column " + name);
    return std::stod(rows.at(row).at(it->second));
  }
  const std::string& text(std::size_t row, const std::string& name) const {
    const auto it = column.find(name);
    if (it == column.end()) throw std::runtime_error("flight_log.csv has no column " + name);
    return rows.at(row).at(it->second);
  }
};

inline std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> f;
  std::stringstream ss(line);
  std::string x;
  while (std::getline(ss, x, ',')) f.push_back(x);
  return f;
}

inline FlightLog readFlightLog(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  FlightLog log;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + " is empty");
  const auto header = splitCsv(line);
  for (std::size_t i = 0; i < header.size(); ++i) log.column[header[i]] = i;
  while (std::getline(in, line)) {
    auto f = splitCsv(line);
    if (f.size() == header.size()) log.rows.push_back(std::move(f));
  }
  return log;
}

}  // namespace mcq::testing
