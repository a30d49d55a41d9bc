#pragma once
// Command-line parsing with the tools' common conventions (CLI11 underneath):
// every tool has --help and --version (both exit 0), and a usage error (an
// unknown option, a missing argument, a value out of range) prints CLI11's
// message and exits kExitBadInput, whatever CLI11's own code for it.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace mcq::tool {

// Adds --version (versionLine(program)) to app.
void addVersionFlag(CLI::App& app, const std::string& program);

// Parses; nullopt when the tool should go on, otherwise the exit code to
// return (0 after --help or --version, kExitBadInput after a usage error).
std::optional<int> parseCommandLine(CLI::App& app, int argc, const char* const* argv);

// The command line as typed, each argument quoted where the shell would need it
// (what summary.txt records as the exact command).
std::string commandLineOf(int argc, const char* const* argv);

}  // namespace mcq::tool
