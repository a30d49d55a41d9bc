#pragma once
// Internal helper of the scenario and campaign parsers: how a relative file
// path in a scenario or campaign file is found.
#include <string>

#include "plan/yaml_fields.hpp"

namespace mcq::ground::detail {

// repo_root if set, else the nearest parent folder of file_dir that holds
// ground/ and simulator/, else the source tree this was built from.
std::string findRepoRoot(const std::string& file_dir, const std::string& repo_root);

// A relative path is tried against file_dir first, then against repo_root.
// require_file: a file found nowhere is an issue on `field` (naming every
// place looked at); else the last candidate is returned. allow_directory: a
// folder is accepted too (a recorded run directory).
std::string resolvePath(const std::string& field, const std::string& value, const std::string& file_dir,
                        const std::string& repo_root, bool require_file, Report& report,
                        bool allow_directory = false);

}  // namespace mcq::ground::detail
