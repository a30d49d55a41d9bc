// The fuzz targets without libFuzzer: runs LLVMFuzzerTestOneInput on every
// file named (or in the folders named), then, with --mutations N, on N
// mutations of each (byte flips, insertions, deletions, truncations,
// duplicated spans), from a fixed seed so every run is the same. A finding
// aborts, as under libFuzzer; so does a peak memory above 1 GiB (the address
// space is capped at 4 GiB so a runaway allocation cannot take the machine):
// the exit code is 0 when every input passed.
//   fuzz_TARGET [--mutations N] FILE_OR_DIR...
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::uint64_t g_state = 0x9E3779B97F4A7C15ull;
std::uint64_t next() {  // xorshift64*
  g_state ^= g_state >> 12;
  g_state ^= g_state << 25;
  g_state ^= g_state >> 27;
  return g_state * 2685821657736338717ull;
}

std::string mutate(std::string s) {
  const int edits = 1 + static_cast<int>(next() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t n = s.size();
    const std::size_t at = n ? next() % n : 0;
    switch (next() % 6) {
      case 0: if (n) s[at] = static_cast<char>(s[at] ^ (1u << (next() % 8))); break;
      case 1: s.insert(at, 1, static_cast<char>(next() & 0xFF)); break;
      case 2: if (n) s.erase(at, 1 + next() % 8); break;
      case 3: s.resize(at); break;
      case 4: if (n) s.insert(at, s.substr(next() % n, 1 + next() % 32)); break;
      default: {
        static const char* tokens[] = {"\n", ":", "- ", "[", "]", "{", "}", "1e308", "-1", "nan", "inf", "\"", "&a", "*a", "!!", "  "};
        s.insert(at, tokens[next() % (sizeof tokens / sizeof *tokens)]);
      }
    }
  }
  return s;
}

void run(const std::string& input) {
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
}

}  // namespace

int main(int argc, char** argv) {
  constexpr rlim_t kAddressSpace = rlim_t{4} << 30;
  const rlimit cap{kAddressSpace, kAddressSpace};
  ::setrlimit(RLIMIT_AS, &cap);
  long mutations = 0;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--mutations") == 0 && i + 1 < argc) {
      mutations = std::strtol(argv[++i], nullptr, 10);
      continue;
    }
    const std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      for (const auto& e : std::filesystem::directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (std::filesystem::is_regular_file(p)) {
      files.push_back(p);
    } else {
      std::fprintf(stderr, "%s: no such file or folder: %s\n", argv[0], argv[i]);
      return 2;
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "%s: no inputs (usage: %s [--mutations N] FILE_OR_DIR...)\n", argv[0], argv[0]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  long runs = 0;
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string seed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    run(seed);
    ++runs;
    for (long m = 0; m < mutations; ++m, ++runs) run(mutate(seed));
  }
  rusage ru{};
  ::getrusage(RUSAGE_SELF, &ru);
  const long peak_mb = ru.ru_maxrss / 1024;
  if (peak_mb > 1024) {
    std::printf("finding: peak memory %ld MB over %ld inputs (limit 1024 MB)\n", peak_mb, runs);
    return 1;
  }
  std::printf("%ld inputs from %zu seeds passed, peak memory %ld MB\n", runs, files.size(), peak_mb);
  return 0;
}
