#pragma once
// Runs the real mcq_ground binary for the tests, on the test's own DDS
// domain, with its output captured; and reads CSV files back.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "app/process.hpp"
#include "test_domain.hpp"
#include "test_files.hpp"

namespace mcq::testing {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string output;  // stdout + stderr
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("mcq_ground_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  ground::app::SpawnSpec spec(std::vector<std::string> args, const std::string& log) const {
    return {MCQ_GROUND_EXE, std::move(args), log, {{"MCQ_DOMAIN", std::to_string(testDomain())}}};
  }

  CliRun run(std::vector<std::string> args, double timeout_s = 30.0) {
    const std::string log = path("cli_" + std::to_string(runs_++) + ".log");
    CliRun r;
    r.code = ground::app::runToEnd(spec(std::move(args), log), timeout_s);
    r.output = readAll(log);
    return r;
  }

  fs::path dir_;
  int runs_ = 0;
};

}  // namespace mcq::testing
