// The test Slurm cluster itself (issue 14.8): it runs an array job's every task
// once, refuses a partition it lacks, and leaves nothing running after stop.
// The sweep's Slurm backend is tested on top of it. Needs root, like CI.
#include <catch2/catch.hpp>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <thread>

#include "quadsim_process.h"
#include "slurm_cluster.h"

using namespace quadsim;
using test::ShellCommand;
using test::SlurmCluster;

namespace {

constexpr int kArrayTasks = 4;
// Bounds a hung sbatch --wait: four 0 s tasks two at a time take ~4 s (REFERENCE.md: ~2 s for four at once).
constexpr const char* kSbatchTimeout_s = "120";
// From a submission to the job running; slurmctld schedules once a second.
constexpr double kJobStartTimeout_s = 30.0;
// The daemons exit 1-2 s after TERM; the script waits up to 10 s before KILL.
constexpr double kExitAfterStop_s = 1.0;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Alive and not a zombie.
bool alive(pid_t pid) {
  if (::kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto paren = text.rfind(')');
  return paren == std::string::npos || text.compare(paren + 1, 3, " Z ") != 0;
}

// Processes whose command line names dir (daemons, job scripts in the spool) or
// whose environment holds its SLURM_CONF (slurmscriptd, slurmstepd, job steps).
std::vector<std::string> processes_of(const std::filesystem::path& dir) {
  const std::string conf = "SLURM_CONF=" + (dir / "slurm.conf").string();
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string pid = entry.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos || !alive(std::stoi(pid))) continue;
    const std::string cmdline = test::read_text(entry.path() / "cmdline");
    const std::string environ_text = test::read_text(entry.path() / "environ");
    if (cmdline.find(dir.string() + "/") != std::string::npos || environ_text.find(conf + '\0') != std::string::npos) {
      std::string shown = cmdline;
      std::replace(shown.begin(), shown.end(), '\0', ' ');
      found.push_back(pid + " " + shown);
    }
  }
  return found;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

}  // namespace

TEST_CASE("slurm cluster: an array job runs every task once, a bad partition is refused, stop ends the daemons") {
  const auto t_start = Clock::now();
  SlurmCluster cluster;
  WARN("slurm cluster: start took " << seconds_since(t_start) << " s");
  const std::filesystem::path state = cluster.state_dir();

  test::write_text(state / "task.sh",
                   "#!/bin/sh\necho \"$SLURM_JOB_ID $SLURM_ARRAY_TASK_ID\" > " + (state / "out_").string() +
                       "$SLURM_ARRAY_TASK_ID.txt\n");
  const auto t_submit = Clock::now();
  ShellCommand sbatch(cluster.shell_env() + "timeout " + kSbatchTimeout_s + " sbatch --parsable --wait --array=0-" +
                      std::to_string(kArrayTasks - 1) + "%2 --time=1 --chdir=" + test::shell_quote(state.string()) +
                      " --output=" + test::shell_quote((state / "slurm-%A_%a.out").string()) + " " +
                      test::shell_quote((state / "task.sh").string()));
  // The first task's output file marks its start (its ~0 s run included).
  const bool first_ran = test::wait_until(
      [&] {
        for (int task = 0; task < kArrayTasks; ++task)
          if (std::filesystem::exists(state / ("out_" + std::to_string(task) + ".txt"))) return true;
        return false;
      },
      kJobStartTimeout_s);
  const double latency_s = seconds_since(t_submit);
  CHECK(first_ran);
  WARN("slurm cluster: submission to first task " << latency_s << " s");

  const int sbatch_exit = sbatch.wait();
  INFO("sbatch output: " << sbatch.output());
  REQUIRE(sbatch_exit == 0);
  WARN("slurm cluster: submission to the whole array done " << seconds_since(t_submit) << " s");
  // --parsable prints "jobid" or "jobid;cluster"; the array's id is one of its tasks' SLURM_JOB_IDs.
  const std::string array_job_id = sbatch.output().substr(0, sbatch.output().find_first_of(";\n"));

  std::set<std::string> job_ids;
  for (int task = 0; task < kArrayTasks; ++task) {
    const std::filesystem::path out = state / ("out_" + std::to_string(task) + ".txt");
    INFO(out);
    REQUIRE(std::filesystem::exists(out));
    std::istringstream line(test::read_text(out));
    std::string job_id;
    int task_read = -1;
    line >> job_id >> task_read;
    CHECK(task_read == task);
    CHECK(job_id.find_first_not_of("0123456789") == std::string::npos);
    job_ids.insert(job_id);
  }
  CHECK(job_ids.size() == static_cast<size_t>(kArrayTasks));
  CHECK(job_ids.count(array_job_id) == 1);

  ShellCommand bad(cluster.shell_env() + "sbatch -p nosuch --wrap true");
  const int bad_exit = bad.wait();
  INFO("sbatch -p nosuch: " << bad.output());
  CHECK(bad_exit != 0);
  CHECK(bad.output().find("nosuch") != std::string::npos);

  const auto t_stop = Clock::now();
  CHECK(cluster.stop() == 0);
  WARN("slurm cluster: stop took " << seconds_since(t_stop) << " s");
  for (const pid_t pid : cluster.daemon_pids()) {
    INFO("daemon pid " << pid);
    CHECK(test::wait_until([&] { return !alive(pid); }, kExitAfterStop_s));
  }
}

TEST_CASE("slurm cluster: after stop nothing of it runs, not even a job it was running") {
  SlurmCluster cluster;
  const std::filesystem::path state = cluster.state_dir();
  ShellCommand submit(cluster.shell_env() + "sbatch --parsable --output=/dev/null --wrap 'sleep 300'");
  REQUIRE(submit.wait() == 0);
  const bool running = test::wait_until(
      [&] {
        ShellCommand squeue(cluster.shell_env() + "squeue -h -t R -o %i");
        squeue.wait();
        return !squeue.output().empty();
      },
      kJobStartTimeout_s);
  REQUIRE(running);
  CHECK(!processes_of(state).empty());  // the scan below sees the cluster while it runs

  CHECK(cluster.stop() == 0);
  for (const pid_t pid : cluster.daemon_pids()) {
    INFO("daemon pid " << pid);
    CHECK(test::wait_until([&] { return !alive(pid); }, kExitAfterStop_s));
  }
  const std::vector<std::string> left = processes_of(state);
  INFO("still running:\n" << joined(left));
  CHECK(left.empty());
  CHECK(cluster.stop() == 0);  // idempotent
}
