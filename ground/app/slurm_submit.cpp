#include "app/slurm_submit.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/process.hpp"

namespace mcq::ground::app {

namespace fs = std::filesystem;

namespace {

// One word for bash, whatever it holds.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string readAll(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

void writeScript(const std::string& path, const std::string& text) {
  {
    std::ofstream f(path);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path);
  }
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
}

}  // namespace

std::string slurmRunScript(const SlurmCampaign& c, const SlurmOptions& o) {
  const std::string slurm_dir = (fs::path(c.out_dir) / "slurm").string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# mcq_campaign " << c.campaign_path << " on Slurm: run number $SLURM_ARRAY_TASK_ID of " << c.runs
    << " (the campaign's order, its matrix expanded) into " << c.out_dir << "/<label>/.\n"
    << "#SBATCH --job-name=" << quoted("mcq-" + c.name) << "\n"
    << "#SBATCH --array=0-" << (c.runs == 0 ? 0 : c.runs - 1) << "\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n"
    << "#SBATCH --output=" << slurm_dir << "/run-%a.log\n"
    << "# A run's three processes share its node: Fast DDS over shared memory only,\n"
    << "# so no sample of this run leaves the node and no run on another node is heard.\n"
    << "export MCQ_DDS_HOST_ONLY=1\n"
    << "exec " << quoted(c.campaign_exe) << ' ' << quoted(c.campaign_path) << " --out " << quoted(c.out_dir)
    << " --task \"$SLURM_ARRAY_TASK_ID\" --quiet";
  for (const auto& a : c.run_args) s << ' ' << quoted(a);
  s << "\n";
  return s.str();
}

std::string slurmCompareScript(const SlurmCampaign& c) {
  const std::string slurm_dir = (fs::path(c.out_dir) / "slurm").string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# mcq_campaign " << c.campaign_path << " on Slurm: the comparison of every run, after the array.\n"
    << "#SBATCH --job-name=" << quoted("mcq-" + c.name + "-compare") << "\n"
    << "#SBATCH --output=" << slurm_dir << "/compare.log\n"
    << "exec " << quoted(c.campaign_exe) << ' ' << quoted(c.campaign_path) << " --out " << quoted(c.out_dir)
    << " --compare-only\n";
  return s.str();
}

std::string parsableJobId(const std::string& out) {
  std::string line;
  std::stringstream lines(out);
  std::string id;
  while (std::getline(lines, line)) {
    const auto end = line.find_first_of(";\r");
    const std::string first = line.substr(0, end);
    if (!first.empty() && first.find_first_not_of("0123456789") == std::string::npos) id = first;
  }
  if (id.empty()) throw std::runtime_error("sbatch gave no job id: " + (out.empty() ? std::string("(no output)") : out));
  return id;
}

SlurmJobs submitToSlurm(const SlurmCampaign& c, const SlurmOptions& o, std::FILE* log) {
  if (c.runs == 0) throw std::runtime_error("the campaign has no run to submit");
  const fs::path dir = fs::path(c.out_dir) / "slurm";
  fs::create_directories(dir);
  SlurmJobs jobs;
  jobs.run_script = (dir / "run.sbatch").string();
  jobs.compare_script = (dir / "compare.sbatch").string();
  writeScript(jobs.run_script, slurmRunScript(c, o));
  writeScript(jobs.compare_script, slurmCompareScript(c));
  std::fprintf(log, "mcq_campaign: Slurm job scripts %s and %s\n", jobs.run_script.c_str(), jobs.compare_script.c_str());
  if (o.dry_run) return jobs;

  const char* path = std::getenv("PATH");
  const std::string sbatch = findOnPath("sbatch", path ? path : "/usr/bin:/bin");
  if (sbatch.empty())
    throw std::runtime_error("sbatch not found on PATH: install Slurm's client (Debian: slurm-client) or leave --slurm out");
  auto submit = [&](std::vector<std::string> args, const std::string& what, bool wait_for_end) {
    const std::string out = (dir / (what + ".submit.log")).string();
    fs::remove(out);
    std::vector<std::string> all{"--parsable"};
    all.insert(all.end(), o.sbatch_options.begin(), o.sbatch_options.end());
    all.insert(all.end(), args.begin(), args.end());
    // sbatch --wait blocks until the job ends; without it sbatch returns at once.
    const int rc = runToEnd({sbatch, all, out, {}}, wait_for_end ? 30.0 * 24 * 3600 : 120.0);
    const std::string text = readAll(out);
    if (rc != 0 && !(wait_for_end && !text.empty() && rc > 0))
      throw std::runtime_error("sbatch (" + what + ") exited " + std::to_string(rc) + ": " + text);
    return std::make_pair(parsableJobId(text), rc);
  };
  jobs.array_job_id = submit({jobs.run_script}, "run", false).first;
  std::fprintf(log, "mcq_campaign: submitted job array %s (%zu runs)\n", jobs.array_job_id.c_str(), c.runs);
  std::vector<std::string> cmp{"--dependency=afterany:" + jobs.array_job_id};
  if (o.wait) cmp.push_back("--wait");
  cmp.push_back(jobs.compare_script);
  if (o.wait) std::fprintf(log, "mcq_campaign: waiting for the compare job (--slurm-wait)\n");
  std::fflush(log);
  const auto [id, rc] = submit(cmp, "compare", o.wait);
  jobs.compare_job_id = id;
  if (o.wait) jobs.compare_exit = rc;
  std::fprintf(log, "mcq_campaign: submitted compare job %s (after the array)%s\n", jobs.compare_job_id.c_str(),
               o.wait ? (", exit " + std::to_string(rc)).c_str() : "");
  return jobs;
}

}  // namespace mcq::ground::app
