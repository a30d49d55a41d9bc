#pragma once
// mcq_campaign --slurm: the campaign as a Slurm job array (one run per array
// task, `mcq_campaign --task $SLURM_ARRAY_TASK_ID`) and a compare job that
// depends on the whole array (`mcq_campaign --compare-only`), written into
// <out>/slurm/ and submitted with sbatch. Slurm schedules; mcq_campaign only
// describes the work. docs/campaigns.md.
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace mcq::ground::app {

struct SlurmOptions {
  std::vector<std::string> sbatch_options;  // --slurm-option: passed to both sbatch calls (e.g. --partition=P)
  int cpus_per_task = 2;                    // a mission is three processes; the flight has a worker thread
  bool wait = false;                        // --slurm-wait: return when the compare job ended, with its exit code
  bool dry_run = false;                     // --slurm-dry-run: write the scripts, submit nothing
};

// What the array task runs, apart from the task index.
struct SlurmCampaign {
  std::string name;           // the campaign's, for the job names
  std::string campaign_path;  // absolute
  std::string out_dir;        // absolute
  std::string campaign_exe;   // absolute path of mcq_campaign
  std::size_t runs = 0;       // array size
  std::vector<std::string> run_args;  // extra mcq_campaign options for each run (--wall-limit, --bin-dir, ...)
};

struct SlurmJobs {
  std::string run_script, compare_script;  // <out>/slurm/run.sbatch, compare.sbatch
  std::string array_job_id, compare_job_id;  // empty with dry_run
  int compare_exit = -1;                     // with wait: the compare job's exit code (sbatch --wait's)
};

// The job scripts' texts (tested without Slurm).
std::string slurmRunScript(const SlurmCampaign& c, const SlurmOptions& o);
std::string slurmCompareScript(const SlurmCampaign& c);

// The job id of `sbatch --parsable`'s output ("123" or "123;cluster");
// throws std::runtime_error quoting the output when there is none.
std::string parsableJobId(const std::string& sbatch_output);

// Writes both scripts and, unless dry_run, submits the array and then the
// compare job (--dependency=afterany:<array>). Throws std::runtime_error with
// sbatch's own message when it is missing or refuses.
SlurmJobs submitToSlurm(const SlurmCampaign& c, const SlurmOptions& o, std::FILE* log);

}  // namespace mcq::ground::app
