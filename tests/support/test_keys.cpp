// Every test binary that links this takes part in DDS with security on, as
// the processes do: one key folder for the build tree's tests
// (build/test-keys), made on first use (or when it no longer passes the
// checks, e.g. expired, or misses a topic of the topology) and given to the test and to every process it starts
// through $MCQ_KEYS. A folder named by $MCQ_KEYS already is kept;
// $MCQ_SECURITY=off runs the tests without security.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "security/security.hpp"

namespace {

namespace fs = std::filesystem;
namespace sec = mcq::dds::security;

// Whether the role's permissions name every topic the topology gives it: a
// folder made before a topic was added denies it, and is made again.
bool grantsEveryTopic(const std::string& dir, mcq::dds::topology::Process role) {
  std::ifstream f(sec::roleFiles(dir, role).permissions);
  const std::string xml{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
  for (const auto& r : mcq::dds::topology::kRoutes) {
    bool endpoint = r.publisher.process == role;
    for (std::size_t i = 0; i < r.subscriber_count; ++i) endpoint = endpoint || r.subscribers[i].process == role;
    if (endpoint && xml.find(">" + std::string(r.topic) + "<") == std::string::npos) return false;
  }
  return true;
}

bool usable(const std::string& dir) {
  try {
    for (auto r : {mcq::dds::topology::Process::Sim, mcq::dds::topology::Process::Flight,
                   mcq::dds::topology::Process::Ground}) {
      sec::checkRoleFiles(dir, r);
      if (!grantsEveryTopic(dir, r)) return false;
    }
    return true;
  } catch (const sec::SecurityError&) {
    return false;
  }
}

class TestKeys : public ::testing::Environment {
 public:
  void SetUp() override {
    const sec::Settings s = sec::settingsFromEnvironment();
    if (!s.enabled || !s.keys_dir.empty()) return;
    const std::string dir = std::string(MCQ_BINARY_DIR) + "/test-keys";
    if (!usable(dir)) {
      // Made aside and renamed into place: test processes run in parallel.
      const std::string tmp = dir + ".new-" + std::to_string(::getpid());
      std::error_code ec;
      fs::remove_all(tmp, ec);
      sec::makeKeyFolder(tmp, {365, false, "openssl"});
      if (!usable(dir)) {
        const std::string old = dir + ".old-" + std::to_string(::getpid());
        fs::rename(dir, old, ec);
        fs::rename(tmp, dir, ec);
        fs::remove_all(old, ec);
      }
      fs::remove_all(tmp, ec);
      if (!usable(dir)) throw sec::SecurityError("test key folder " + dir + " could not be made");
    }
    ::setenv("MCQ_KEYS", dir.c_str(), 1);
  }
};

const auto* const kRegistered = ::testing::AddGlobalTestEnvironment(new TestKeys);

}  // namespace
