#include "tool/cli.hpp"

#include "tool/exit_codes.hpp"
#include "tool/version.hpp"

namespace mcq::tool {

std::string versionLine(const std::string& program) {
  return program + " " + version() + " (commit " + sourceCommit() + ")";
}

void addVersionFlag(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", versionLine(program), "print the version and source commit, then exit");
}

std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // exit() prints help/version to stdout, errors to stderr, and returns
    // 0 for --help and --version; every other code means a usage error.
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  return std::nullopt;
}

std::string commandLineOf(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i] ? argv[i] : "";
    if (i > 0) out += ' ';
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                         "0123456789-_./=:,+@%") == std::string::npos;
    if (plain) {
      out += a;
      continue;
    }
    // Single quotes keep everything literal; a single quote itself is closed, escaped, reopened.
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace mcq::tool
