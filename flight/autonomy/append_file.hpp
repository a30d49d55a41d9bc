#pragma once
// Opening a log file to append to it after a restart: a row cut short by the
// end of the earlier process is ended first, so the next row starts a line
// of its own (the readers skip the short one).
#include <filesystem>
#include <fstream>
#include <string>

namespace mcq::autonomy {

// Opens `path` to append; true if the file already had content.
inline bool openToAppend(std::ofstream& out, const std::string& path) {
  std::error_code ec;
  const bool had = std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > 0;
  bool cut = false;
  if (had) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(-1, std::ios::end);
    char last = '\n';
    in.get(last);
    cut = last != '\n';
  }
  out.open(path, std::ios::app);
  if (cut) out << '\n';
  return had;
}

}  // namespace mcq::autonomy
