#pragma once
// The version of the project and the source commit a binary was built from,
// as every tool's --version and every run's summary.txt report them.
#include <string>

namespace mcq::tool {

// The project's version (CMakeLists.txt, project(... VERSION)).
const char* version();
// The git commit the build was made from: 12 hex digits, "-dirty" appended
// when tracked files differed from it, "unknown" outside a git checkout.
const char* sourceCommit();

// "<program> <version> (commit <commit>)": the --version line.
std::string versionLine(const std::string& program);

}  // namespace mcq::tool
