#include "report/csv_recorder.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <utility>

namespace mcq::ground {

CsvRecorder::CsvRecorder(const std::string& path, std::vector<std::string> columns)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw CsvError("CSV '" + path + "': no columns given");
  file_ = std::fopen(path.c_str(), "wb");
  if (file_ == nullptr)
    throw CsvError("CSV '" + path + "': cannot create: " + std::strerror(errno));
  line_.clear();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) line_ += ',';
    line_ += quote(columns_[i]);
  }
  writeLine();
}

CsvRecorder CsvRecorder::appendTo(const std::string& path, std::vector<std::string> columns) {
  if (columns.empty()) throw CsvError("CSV '" + path + "': no columns given");
  std::string text;
  if (std::FILE* in = std::fopen(path.c_str(), "rb")) {
    char buf[65536];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, in)) > 0) text.append(buf, n);
    std::fclose(in);
  }
  if (text.empty()) return CsvRecorder(path, std::move(columns));
  CsvRecorder r;
  r.path_ = path;
  r.columns_ = std::move(columns);
  std::string header;
  for (std::size_t i = 0; i < r.columns_.size(); ++i) header += (i ? "," : "") + quote(r.columns_[i]);
  if (text.compare(0, header.size() + 1, header + "\n") != 0)
    throw CsvError("CSV '" + path + "': cannot append: its header is not " + header);
  // Rows: line breaks outside quotes after the header.
  bool quoted = false;
  for (std::size_t i = header.size() + 1; i < text.size(); ++i) {
    if (text[i] == '"') quoted = !quoted;
    else if (text[i] == '\n' && !quoted) ++r.rows_;
  }
  r.file_ = std::fopen(path.c_str(), "ab");
  if (r.file_ == nullptr) throw CsvError("CSV '" + path + "': cannot append: " + std::strerror(errno));
  if (text.back() != '\n') {
    ++r.rows_;
    std::fputc('\n', r.file_);
    std::fflush(r.file_);
  }
  return r;
}

CsvRecorder::~CsvRecorder() { close(); }

CsvRecorder::CsvRecorder(CsvRecorder&& o) noexcept
    : path_(std::move(o.path_)),
      columns_(std::move(o.columns_)),
      file_(std::exchange(o.file_, nullptr)),
      line_(std::move(o.line_)),
      rows_(o.rows_) {}

CsvRecorder& CsvRecorder::operator=(CsvRecorder&& o) noexcept {
  if (this != &o) {
    close();
    path_ = std::move(o.path_);
    columns_ = std::move(o.columns_);
    file_ = std::exchange(o.file_, nullptr);
    line_ = std::move(o.line_);
    rows_ = o.rows_;
  }
  return *this;
}

void CsvRecorder::close() {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
}

void CsvRecorder::writeLine() {
  if (file_ == nullptr) throw CsvError("CSV '" + path_ + "': file is closed");
  line_ += '\n';
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size() ||
      std::fflush(file_) != 0)
    throw CsvError("CSV '" + path_ + "': write failed: " + std::strerror(errno));
}

void CsvRecorder::append(const std::vector<std::string>& fields) {
  if (fields.size() != columns_.size())
    throw CsvError("CSV '" + path_ + "': row has " + std::to_string(fields.size()) +
                   " fields, header has " + std::to_string(columns_.size()));
  line_.clear();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i) line_ += ',';
    line_ += quote(fields[i]);
  }
  writeLine();
  ++rows_;
}

void CsvRecorder::append(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw CsvError("CSV '" + path_ + "': row has " + std::to_string(values.size()) +
                   " values, header has " + std::to_string(columns_.size()));
  line_.clear();
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) line_ += ',';
    line_ += formatNumber(values[i]);
  }
  writeLine();
  ++rows_;
}

std::string CsvRecorder::quote(const std::string& f) {
  const bool needs = f.find_first_of(",\"\r\n") != std::string::npos ||
                     (!f.empty() && (f.front() == ' ' || f.back() == ' '));
  if (!needs) return f;
  std::string q = "\"";
  for (char c : f) {
    if (c == '"') q += '"';
    q += c;
  }
  q += '"';
  return q;
}

std::string CsvRecorder::formatNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}  // namespace mcq::ground
