#pragma once
// Append-only CSV file for run recording: the header first, then each row
// written and flushed as it arrives, so a crash of the ground process loses
// nothing already received. RFC 4180 quoting of text fields.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcq::ground {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CsvRecorder {
 public:
  // Creates (truncates) path and writes the header. Throws CsvError naming
  // the path if it cannot be opened, or if columns is empty.
  CsvRecorder(const std::string& path, std::vector<std::string> columns);
  // Opens path to append, never truncating: a file that exists must start
  // with this header (else CsvError naming it); rows() counts its rows. A
  // missing or empty file is created with the header. A last row cut short
  // (the writer was killed in it) is ended with a line break.
  static CsvRecorder appendTo(const std::string& path, std::vector<std::string> columns);
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;
  CsvRecorder(CsvRecorder&& other) noexcept;
  CsvRecorder& operator=(CsvRecorder&& other) noexcept;

  // One row, as many fields as columns (else CsvError); flushed before returning.
  void append(const std::vector<std::string>& fields);
  void append(const std::vector<double>& values);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }

  // "a,b" -> "\"a,b\""; quotes doubled; plain fields unchanged.
  static std::string quote(const std::string& field);
  // Shortest round-trip-safe text of a number ("%.10g"; "nan", "inf", "-inf").
  static std::string formatNumber(double v);

 private:
  CsvRecorder() = default;
  void writeLine();  // line_ -> file, flush
  void close();

  std::string path_;
  std::vector<std::string> columns_;
  std::FILE* file_ = nullptr;
  std::string line_;  // reused buffer: no allocation per row once warmed up
  std::size_t rows_ = 0;
};

}  // namespace mcq::ground
