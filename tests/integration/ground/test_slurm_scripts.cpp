// mcq_campaign --slurm's job scripts and sbatch's answers, without Slurm
// (app/slurm_submit.hpp); a real single-node Slurm flies them in
// tests/integration/slurm.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "app/slurm_submit.hpp"

namespace mcq::ground::app {
namespace {

namespace fs = std::filesystem;

SlurmCampaign campaign(const fs::path& out) {
  SlurmCampaign c;
  c.name = "paper-study";
  c.campaign_path = "/data/it's here/study.yaml";  // a quote and a space
  c.out_dir = out.string();
  c.campaign_exe = "/opt/mcq/bin/mcq_campaign";
  c.runs = 12;
  c.run_args = {"--wall-limit", "900"};
  return c;
}

TEST(SlurmScripts, TheArrayHasOneTaskPerRunAndStaysOnItsNode) {
  SlurmOptions o;
  o.cpus_per_task = 3;
  const std::string s = slurmRunScript(campaign("/tmp/out"), o);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_NE(s.find("#SBATCH --array=0-11\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --cpus-per-task=3\n"), std::string::npos) << s;
  EXPECT_NE(s.find("#SBATCH --output=/tmp/out/slurm/run-%a.log\n"), std::string::npos) << s;
  EXPECT_NE(s.find("export MCQ_DDS_HOST_ONLY=1\n"), std::string::npos) << s;
  EXPECT_NE(s.find("exec '/opt/mcq/bin/mcq_campaign' '/data/it'\\''s here/study.yaml' --out '/tmp/out' "
                   "--task \"$SLURM_ARRAY_TASK_ID\" --quiet '--wall-limit' '900'\n"),
            std::string::npos)
      << s;
  const std::string c = slurmCompareScript(campaign("/tmp/out"));
  EXPECT_NE(c.find("--compare-only\n"), std::string::npos) << c;
  EXPECT_NE(c.find("#SBATCH --output=/tmp/out/slurm/compare.log\n"), std::string::npos) << c;
  EXPECT_EQ(c.find("--array"), std::string::npos) << c;
}

TEST(SlurmScripts, DryRunWritesExecutableScriptsBashCanParse) {
  const fs::path dir = fs::temp_directory_path() / ("mcq_slurm_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  SlurmOptions o;
  o.dry_run = true;
  std::FILE* log = std::tmpfile();
  const auto jobs = submitToSlurm(campaign(dir / "out"), o, log);
  std::fclose(log);
  EXPECT_TRUE(jobs.array_job_id.empty());
  for (const auto& p : {jobs.run_script, jobs.compare_script}) {
    ASSERT_TRUE(fs::is_regular_file(p)) << p;
    EXPECT_EQ(::access(p.c_str(), X_OK), 0) << p;
    EXPECT_EQ(std::system(("bash -n '" + p + "'").c_str()), 0) << p;
  }
  fs::remove_all(dir);
}

TEST(SlurmScripts, JobIdsFromParsableOutput) {
  EXPECT_EQ(parsableJobId("4711\n"), "4711");
  EXPECT_EQ(parsableJobId("4711;cluster-a\n"), "4711");
  EXPECT_EQ(parsableJobId("sbatch: warning: something\n88\n"), "88");
  EXPECT_THROW(parsableJobId("sbatch: error: Batch job submission failed: Invalid partition name specified\n"),
               std::runtime_error);
  EXPECT_THROW(parsableJobId(""), std::runtime_error);
}

}  // namespace
}  // namespace mcq::ground::app
