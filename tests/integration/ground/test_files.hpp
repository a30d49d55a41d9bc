#pragma once
// Small file helpers of the ground/app tests: read a file, count its lines,
// parse a CSV back, wait (bounded) for a condition on a file.
#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mcq::testing {

inline std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Waits (polling, bounded) for a condition the test cannot be notified of,
// such as a row appearing in a file written by another process.
inline bool eventually(const std::function<bool()>& cond, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::milliseconds(static_cast<long long>(timeout_s * 1000));
  while (!cond()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// RFC 4180 (quotes, doubled quotes, commas inside quotes; no newlines in fields).
inline std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f(1);
    bool q = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      if (q) {
        if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
          f.back() += '"';
          ++i;
        } else if (c == '"') {
          q = false;
        } else {
          f.back() += c;
        }
      } else if (c == '"') {
        q = true;
      } else if (c == ',') {
        f.emplace_back();
      } else if (c != '\r') {
        f.back() += c;
      }
    }
    rows.push_back(std::move(f));
  }
  return rows;
}

inline std::size_t lineCount(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace mcq::testing
