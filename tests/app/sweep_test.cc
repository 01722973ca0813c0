// quadsim sweep (issue 14): the sweep file's expansion and checks, each point
// an isolated run, failed points as results, determinism across job counts,
// resume, aggregate, interruption, and the Slurm backend on a real
// single-node cluster (tests/app/slurm_cluster.h) that the test starts.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "app/outputs/summary.h"
#include "app/scenarios/summary_schema.h"
#include "app/sweep/sweep.h"
#include "app/sweep/sweep_slurm.h"
#include "core/input_error.h"
#include "quadsim_process.h"
#include "slurm_cluster.h"
#include "test_paths.h"

using namespace quadsim;
using test::QuadsimProcess;
using Json = nlohmann::json;

namespace {

namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitSlurmFailed = 7;
constexpr int kExitSigint = 130;
// Standing at stand.kp 0 the base drops below evaluation.min_base_height_m in 0.5 s.
constexpr const char* kFallingKp = "[0, 0, 0]";

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

const std::string kStand = (test::source_dir() / "configs/stand.yaml").string();

// A sweep file in dir: four stand gains (one that falls) x two seeds, 2 s each.
fs::path write_stand_sweep(const fs::path& dir, const std::string& extra = "") {
  const fs::path file = dir / "stand_gains.yaml";
  test::write_text(file, "base: " + kStand + "\n"
                         "set: [duration_s=2]\n"
                         "axes:\n"
                         "  - key: stand.kp_Nm_per_rad\n"
                         "    values: [" + std::string(kFallingKp) + ", [100, 100, 100], [200, 200, 200], [300, 300, 300]]\n"
                         "seeds: 2\n"
                         "metrics: [base_height_mean_m, fell, max_tilt_rad]\n"
                         "success: \"fell == false and base_height_mean_m > 0.4\"\n"
                         "timeout_s: 120\n" + extra);
  return file;
}

Json read_json(const fs::path& file) { return Json::parse(test::read_text(file)); }

// Runs quadsim to the end; returns the exit code.
int run_quadsim(const std::vector<std::string>& args, const fs::path& capture, std::string* err = nullptr,
            const std::vector<std::string>& env = {}) {
  QuadsimProcess p(args, capture, {}, env);
  REQUIRE(p.started());
  const int code = exit_code(p.wait());
  if (err) *err = p.err();
  return code;
}

// sweep.json's points without what legitimately differs between runs (wall time, Slurm ids).
Json comparable(Json sweep) {
  for (auto& p : sweep["points"]) {
    p.erase("wall_s");
    p.erase("slurm_job_id");
    p.erase("slurm_array_task_id");
  }
  return sweep["points"];
}

std::string one_line_error(const std::string& err) {
  std::string e = err;
  while (!e.empty() && e.back() == '\n') e.pop_back();
  return e;
}

// A sweep file of stand.yaml plus `body`, swept into dir/out (with --dry-run too
// when `dry_run_too`): exit 2, one line naming the file and holding each of
// `expected`, and nothing written.
void check_sweep_refused(const fs::path& dir, const std::string& body, const std::vector<std::string>& expected,
                         bool dry_run_too) {
  const fs::path file = dir / "bad.yaml";
  test::write_text(file, "base: " + kStand + "\n" + body);
  const fs::path out = dir / "out";
  for (const bool dry : {false, true}) {
    if (dry && !dry_run_too) continue;
    INFO((dry ? "with --dry-run" : "without --dry-run"));
    std::vector<std::string> args = {"sweep", file.string(), "--out", out.string()};
    if (dry) args.push_back("--dry-run");
    std::string err;
    CHECK(run_quadsim(args, dir, &err) == kExitBadInput);
    const std::string line = one_line_error(err);
    CHECK(line.find('\n') == std::string::npos);
    CHECK(line.rfind("quadsim: error: " + file.string(), 0) == 0);
    for (const auto& e : expected) CHECK(line.find(e) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
  }
}

}  // namespace

TEST_CASE("sweep: a grid expands in order, with exact range ends, seeds innermost", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_grid");
  const fs::path file = dir / "grid.yaml";
  test::write_text(file, "base: " + kStand + "\n"
                         "axes:\n"
                         "  - {key: duration_s, range: {from: 0.2, to: 0.9, count: 3}}\n"
                         "  - {key: stand.kp_Nm_per_rad, values: [[100, 100, 100], [200, 200, 200]]}\n"
                         "seeds: [5, 7]\n");
  const app::SweepPlan plan = app::load_sweep(file);
  REQUIRE(plan.points.size() == 12);
  CHECK(plan.axis_keys == std::vector<std::string>{"duration_s", "stand.kp_Nm_per_rad"});
  CHECK(plan.points[0].values == std::vector<std::string>{"0.2", "[100, 100, 100]"});
  CHECK(plan.points[0].seed == 5);
  CHECK(plan.points[1].seed == 7);
  CHECK(plan.points[2].values == std::vector<std::string>{"0.2", "[200, 200, 200]"});
  CHECK(plan.points[4].values[0] == "0.55");
  CHECK(plan.points[11].values == std::vector<std::string>{"0.9", "[200, 200, 200]"});
  CHECK(plan.points[3].overrides ==
        std::vector<std::string>{"duration_s=0.2", "stand.kp_Nm_per_rad=[200, 200, 200]", "seed=7"});
  std::set<std::string> ids;
  for (const auto& p : plan.points) ids.insert(p.id());
  CHECK(ids.size() == plan.points.size());
  CHECK(plan.points[5].id().substr(0, 5) == "0005-");
  // The same file gives the same identities; a changed value a new one.
  CHECK(app::load_sweep(file).points[3].hash == plan.points[3].hash);
  CHECK(plan.points[0].hash != plan.points[2].hash);
}

TEST_CASE("sweep: log ranges, zip, random and Latin hypercube samples", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_combine");
  auto plan_of = [&](const std::string& body) {
    const fs::path file = dir / "s.yaml";
    test::write_text(file, "base: " + kStand + "\n" + body);
    return app::load_sweep(file);
  };
  SECTION("log") {
    const auto plan = plan_of("axes: [{key: duration_s, range: {from: 0.1, to: 10, count: 3, scale: log}}]\n");
    REQUIRE(plan.points.size() == 3);
    CHECK(plan.points[0].values[0] == "0.1");
    CHECK(plan.points[1].values[0] == "1");  // exp(log 0.1 + log 100 / 2), its last-bit noise rounded off
    CHECK(plan.points[2].values[0] == "10");
  }
  SECTION("zip") {
    const auto plan = plan_of("combine: zip\naxes:\n  - {key: duration_s, values: [1, 2]}\n"
                              "  - {key: log.rate_hz, values: [50, 100]}\n");
    REQUIRE(plan.points.size() == 2);
    CHECK(plan.points[1].values == std::vector<std::string>{"2", "100"});
  }
  SECTION("latin hypercube: one sample in each stratum of each axis, the same for the same sample_seed") {
    constexpr int kSamples = 10;
    const std::string body = "combine: latin_hypercube\nsamples: 10\nsample_seed: 3\naxes:\n"
                             "  - {key: duration_s, range: {from: 1, to: 2, count: 2}}\n"
                             "  - {key: log.rate_hz, range: {from: 10, to: 110, count: 2}}\n";
    const auto plan = plan_of(body);
    REQUIRE(plan.points.size() == kSamples);
    for (int a = 0; a < 2; ++a) {
      const double from = a == 0 ? 1.0 : 10.0, to = a == 0 ? 2.0 : 110.0;
      std::set<int> strata;
      for (const auto& p : plan.points) {
        const double v = std::stod(p.values[a]);
        CHECK(v >= from);
        CHECK(v < to);
        strata.insert(static_cast<int>(std::floor((v - from) / (to - from) * kSamples)));
      }
      CHECK(strata.size() == kSamples);
    }
    CHECK(plan_of(body).points[4].values == plan.points[4].values);
    CHECK(plan_of(body.substr(0, body.find("sample_seed")) + "sample_seed: 4" +
                  body.substr(body.find("sample_seed") + 14))
              .points[4]
              .values != plan.points[4].values);
  }
  SECTION("random: within the range, reproducible") {
    const std::string body = "combine: random\nsamples: 20\naxes: [{key: duration_s, range: {from: 1, to: 3, count: 2}}]\n";
    const auto plan = plan_of(body);
    REQUIRE(plan.points.size() == 20);
    for (const auto& p : plan.points) {
      CHECK(std::stod(p.values[0]) >= 1.0);
      CHECK(std::stod(p.values[0]) <= 3.0);
    }
    CHECK(plan_of(body).points[7].values == plan.points[7].values);
  }
}

TEST_CASE("sweep: a bad sweep file is one line naming what is wrong, exit 2, nothing written", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_bad");
  struct Case {
    const char* what;
    std::string body;
    std::vector<std::string> expected;  // substrings of the one line
  };
  const std::vector<Case> cases = {
      {"unknown axis key", "axes: [{key: stand.no_such_key, values: [1]}]\n", {"axes[0]", "no_such_key", "unknown key"}},
      {"out-of-range value", "axes: [{key: duration_s, values: [1, -2]}]\n", {"axes[0]", "value -2", "duration_s"}},
      {"empty axis", "axes: [{key: duration_s, values: []}]\n", {"axes[0]", "no values"}},
      {"malformed criterion", "axes: [{key: duration_s, values: [1]}]\nsuccess: \"fell == \"\n", {"success", "column"}},
      {"values and range", "axes: [{key: duration_s, values: [1], range: {from: 1, to: 2, count: 2}}]\n",
       {"axes[0]", "both values and range"}},
      {"log range through 0", "axes: [{key: duration_s, range: {from: 0, to: 2, count: 3, scale: log}}]\n",
       {"axes[0].range", "log scale"}},
      {"zero seeds", "axes: [{key: duration_s, values: [1]}]\nseeds: 0\n", {"seeds", "count 0"}},
      {"zip of unequal axes", "combine: zip\naxes: [{key: duration_s, values: [1, 2]}, {key: seed, values: [1]}]\n",
       {"seed"}},
      {"unknown sweep key", "axes: [{key: duration_s, values: [1]}]\nspeed: 3\n", {"speed", "unknown key"}},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    check_sweep_refused(dir, c.body, c.expected, false);
  }
}

TEST_CASE("sweep: --dry-run lists the points and writes nothing", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_dry");
  const fs::path file = write_stand_sweep(dir);
  const fs::path out = dir / "out";
  QuadsimProcess p({"sweep", file.string(), "--out", out.string(), "--dry-run"}, dir);
  REQUIRE(exit_code(p.wait()) == kExitOk);
  CHECK(p.out().find("0007-") != std::string::npos);
  CHECK(p.out().find("8 points") != std::string::npos);
  CHECK_FALSE(fs::exists(out));
}

TEST_CASE("sweep: local points are isolated runs; a falling point is a result; jobs 1 and 2 give the same outputs; "
          "resume runs only what is missing; aggregate rebuilds the table",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_local");
  const fs::path file = write_stand_sweep(dir);
  const fs::path out2 = dir / "jobs2", out1 = dir / "jobs1";
  std::string err;
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out2.string(), "--jobs", "2"}, dir, &err) == kExitOk);
  INFO(err);
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out1.string(), "--jobs", "1", "--quiet"}, dir) == kExitOk);
  const Json sweep = read_json(out2 / "sweep.json");
  REQUIRE(sweep["points"].size() == 8);
  CHECK(sweep["counts"]["done"] == 8);
  CHECK(sweep["counts"]["failed"] == 2);
  for (const Json& p : sweep["points"]) {
    INFO(p.dump());
    const bool falls = p["values"]["stand.kp_Nm_per_rad"] == Json::parse(kFallingKp);
    CHECK(p["status"] == (falls ? "fell" : "ok"));
    CHECK(p["exit_code"] == (falls ? 4 : 0));
    CHECK(p["success"] == !falls);
    if (falls) CHECK(p["reason"].get<std::string>().rfind("fell at t = ", 0) == 0);
    // Each point its own directory, named by index and hash, with a whole run in it.
    const fs::path point = out2 / "points" / p["id"].get<std::string>();
    CHECK(fs::exists(point / "summary.json"));
    CHECK(read_json(point / "summary.json")["seed"] == p["seed"]);
    // The same point, another job count: the same log, byte for byte.
    CHECK(test::read_text(point / "log.csv") == test::read_text(out1 / "points" / p["id"].get<std::string>() / "log.csv"));
  }
  CHECK(comparable(sweep) == comparable(read_json(out1 / "sweep.json")));
  // A point is exactly the plain run of its overrides: the same log as `quadsim run` gives.
  {
    const Json& p = sweep["points"][3];
    std::vector<std::string> args = {"run", kStand, "--out", (dir / "plain").string(), "--quiet"};
    const Json plan = read_json(out2 / "plan.json");
    for (const auto& o : plan["points"][3]["overrides"]) {
      args.push_back("--set");
      args.push_back(o.get<std::string>());
    }
    REQUIRE(run_quadsim(args, dir) == kExitOk);
    CHECK(test::read_text(dir / "plain" / "log.csv") ==
          test::read_text(out2 / "points" / p["id"].get<std::string>() / "log.csv"));
  }
  const std::string csv = test::read_text(out2 / "sweep.csv");
  CHECK(csv.rfind("index,id,stand.kp_Nm_per_rad,seed,status,exit_code,success,wall_s,", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 9);
  CHECK(fs::exists(out2 / "sweep_success.png"));
  CHECK(fs::exists(out2 / "sweep_base_height_mean_m.svg"));

  SECTION("a second run into the same directory runs nothing; a lost point is run again, alone") {
    REQUIRE(run_quadsim({"sweep", file.string(), "--out", out2.string()}, dir, &err) == kExitOk);
    CHECK(err.find("8 already done, 0 to run") != std::string::npos);
    const std::string lost = sweep["points"][5]["id"];
    const auto before = fs::last_write_time(out2 / "points" / sweep["points"][4]["id"].get<std::string>() / "log.csv");
    fs::remove(out2 / "points" / lost / "point.json");
    REQUIRE(run_quadsim({"sweep", file.string(), "--out", out2.string(), "--resume"}, dir, &err) == kExitOk);
    CHECK(err.find("7 already done, 1 to run") != std::string::npos);
    CHECK(fs::exists(out2 / "points" / lost / "point.json"));
    CHECK(fs::last_write_time(out2 / "points" / sweep["points"][4]["id"].get<std::string>() / "log.csv") == before);
    CHECK(comparable(read_json(out2 / "sweep.json")) == comparable(sweep));
  }
  SECTION("aggregate rebuilds sweep.csv and sweep.json from the point directories") {
    const std::string csv_before = test::read_text(out2 / "sweep.csv");
    fs::remove(out2 / "sweep.csv");
    fs::remove(out2 / "sweep.json");
    REQUIRE(run_quadsim({"sweep", "aggregate", out2.string(), "--quiet"}, dir) == kExitOk);
    CHECK(test::read_text(out2 / "sweep.csv") == csv_before);
    CHECK(comparable(read_json(out2 / "sweep.json")) == comparable(sweep));
  }
  SECTION("--resume into a directory with no sweep is an error") {
    CHECK(run_quadsim({"sweep", file.string(), "--out", (dir / "empty").string(), "--resume"}, dir, &err) == kExitBadInput);
    CHECK(err.find("--resume") != std::string::npos);
  }
}

TEST_CASE("sweep: a point past its timeout is killed and recorded; the sweep goes on, the next point too", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_timeout");
  const fs::path file = dir / "timeout.yaml";
  // A 300 s stand takes ~15 s of wall time; the 2 s points finish well inside the timeout, the one after
  // the killed point in a worker of its own.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [2, 300, 2]}]\ntimeout_s: 3\n");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["points"][0]["status"] == "ok");
  CHECK(sweep["points"][1]["status"] == "timeout");
  CHECK(sweep["points"][1]["success"] == false);
  CHECK(sweep["points"][1]["reason"].get<std::string>().find("timeout of 3 s") != std::string::npos);
  CHECK(sweep["points"][2]["status"] == "ok");
}

TEST_CASE("sweep: Ctrl-C stops the sweep, keeps finished points, and a re-run completes it", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_sigint");
  const fs::path file = dir / "long.yaml";
  // The 100 s stand takes ~5 s of wall time: long enough to be interrupted, short enough to run again.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [1, 2, 3, 100]}]\n");
  const fs::path out = dir / "out";
  {
    QuadsimProcess p({"sweep", file.string(), "--out", out.string(), "--jobs", "1"}, dir);
    REQUIRE(p.started());
    // Wait until the 100 s point is running, then interrupt.
    const bool long_running = test::wait_until([&] { return p.err().find("3/4 points done") != std::string::npos; }, 120.0);
    REQUIRE(long_running);
    ::kill(p.pid(), SIGINT);
    CHECK(exit_code(p.wait()) == kExitSigint);
  }
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["counts"]["done"] == 3);
  CHECK(sweep["points"][3]["status"] == "interrupted");
  // The re-run of the same plan finishes the interrupted point without re-running the others.
  std::string err;
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string()}, dir, &err) == kExitOk);
  CHECK(err.find("3 already done, 1 to run") != std::string::npos);
  CHECK(read_json(out / "sweep.json")["counts"]["done"] == 4);
}

TEST_CASE("sweep: the Slurm backend runs every point as an array task on a real cluster, with the local backend's results",
          "[sweep][slurm]") {
  const fs::path dir = test::scratch_dir("sweep_slurm");
  const fs::path file = write_stand_sweep(dir);
  const fs::path local = dir / "local", slurm = dir / "slurm";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", local.string(), "--quiet"}, dir) == kExitOk);

  test::SlurmCluster cluster;  // throws (the test fails) if the cluster cannot start
  std::string err;
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", slurm.string(), "--backend", "slurm", "--wait", "--time-min", "5"}, dir,
                  &err, cluster.env()) == kExitOk);
  INFO(err);
  const std::string job = test::read_text(slurm / "slurm" / "job_id").substr(0, test::read_text(slurm / "slurm" / "job_id").find('\n'));
  const Json sweep = read_json(slurm / "sweep.json");
  REQUIRE(sweep["counts"]["done"] == 8);
  for (const Json& p : sweep["points"]) {
    INFO(p.dump());
    CHECK(p["slurm_job_id"] == job);
    CHECK(p["slurm_array_task_id"] == std::to_string(p["index"].get<int>()));
    const Json summary = read_json(slurm / "points" / p["id"].get<std::string>() / "summary.json");
    CHECK(summary["slurm"]["array_task_id"] == std::to_string(p["index"].get<int>()));
  }
  // The same results as the local backend (the failing points included), wall times aside.
  CHECK(comparable(sweep) == comparable(read_json(local / "sweep.json")));
  CHECK(sweep["counts"]["failed"] == 2);
  CHECK(test::read_text(slurm / "slurm" / "sweep_0.sbatch").find("#SBATCH --array=0-7") != std::string::npos);
  CHECK(test::read_text(slurm / "slurm" / "array_0.tasks") == "0\n1\n2\n3\n4\n5\n6\n7\n");

  SECTION("without --wait it prints the job id and how to aggregate") {
    const fs::path later = dir / "later";
    QuadsimProcess p({"sweep", file.string(), "--out", later.string(), "--backend", "slurm", "--time-min", "5"}, dir, {},
                     cluster.env());
    REQUIRE(exit_code(p.wait()) == kExitOk);
    CHECK(p.out().find_first_of("0123456789") == 0);
    CHECK(p.err().find("quadsim sweep aggregate " + later.string()) != std::string::npos);
  }
  SECTION("a bad partition is one line from sbatch, exit 7") {
    CHECK(run_quadsim({"sweep", file.string(), "--out", (dir / "badpart").string(), "--backend", "slurm", "--partition",
                   "nosuch", "--time-min", "5"},
                  dir, &err, cluster.env()) == kExitSlurmFailed);
    // One error line, after the sweep's own progress lines.
    const std::string line = err.substr(err.find("quadsim: error: "));
    CHECK(one_line_error(line).find('\n') == std::string::npos);
    CHECK(line.find("sbatch failed") != std::string::npos);
    CHECK(line.find("partition") != std::string::npos);
  }
  CHECK(cluster.stop() == 0);
}

namespace {

// sweep.csv without the columns that legitimately differ between backends and runs (wall time, Slurm ids).
std::string csv_without_run_columns(const std::string& csv) {
  const std::set<std::string> drop = {"wall_s", "slurm_job_id", "slurm_array_task_id"};
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (header)
      for (const auto& c : cells) keep.push_back(drop.count(c) == 0);
    REQUIRE(cells.size() == keep.size());  // no quoted commas in these tables
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (keep[i]) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("sweep: a 200-point plan on a cluster with MaxArraySize=10 runs as several arrays of batched tasks, every point "
          "exactly once, with the local pool's sweep.csv",
          "[sweep][slurm]") {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = test::scratch_dir("sweep_slurm_large");
  const fs::path file = dir / "many.yaml";
  constexpr int kPoints = 200;
  constexpr int kMaxArraySize = 10;
  // 100 solver iteration counts x 2 seeds of a 0.05 s stand: 200 distinct, quick points.
  std::string iterations;
  for (int i = 0; i < kPoints / 2; ++i) iterations += (i ? ", " : "") + std::to_string(20 + i);
  // 8 points a task (25 tasks, 3 arrays) keeps the case short; the default rule is the next test case's.
  test::write_text(file, "base: " + kStand + "\nset: [duration_s=0.05]\naxes: [{key: physics.solver_iterations, values: [" +
                             iterations + "]}]\nseeds: 2\nmetrics: [fell, max_tilt_rad]\ntimeout_s: 60\n"
                             "slurm: {points_per_task: 8}\n");
  const fs::path local = dir / "local", slurm = dir / "slurm";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", local.string(), "--quiet"}, dir) == kExitOk);
  const double local_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  test::SlurmCluster cluster({"MaxArraySize=" + std::to_string(kMaxArraySize)});
  const auto t_submit = std::chrono::steady_clock::now();
  std::string err;
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", slurm.string(), "--backend", "slurm", "--wait", "--time-min", "5"}, dir,
                      &err, cluster.env()) == kExitOk);
  INFO(err);
  const double slurm_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_submit).count();
  // The site's limit was read: several arrays, none with an index past MaxArraySize - 1, tasks of several points.
  std::vector<std::string> jobs;
  {
    std::istringstream ids(test::read_text(slurm / "slurm" / "job_id"));
    for (std::string id; std::getline(ids, id);) jobs.push_back(id);
  }
  REQUIRE(jobs.size() > 1);
  std::multiset<int> listed;
  for (std::size_t a = 0; a < jobs.size(); ++a) {
    INFO("array " << a);
    const std::string script = test::read_text(slurm / "slurm" / ("sweep_" + std::to_string(a) + ".sbatch"));
    const auto at = script.find("#SBATCH --array=0-");
    REQUIRE(at != std::string::npos);
    CHECK(std::stoi(script.substr(at + std::string("#SBATCH --array=0-").size())) < kMaxArraySize);
    std::istringstream tasks(test::read_text(slurm / "slurm" / ("array_" + std::to_string(a) + ".tasks")));
    for (std::string task; std::getline(tasks, task);) {
      std::istringstream indices(task);
      for (int i; indices >> i;) listed.insert(i);
    }
  }
  CHECK(listed.size() == kPoints);
  CHECK(std::set<int>(listed.begin(), listed.end()).size() == kPoints);
  CHECK(jobs.size() * kMaxArraySize < kPoints);  // so tasks ran several points each
  // Every point ran exactly once: one line for it in all the tasks' output files together.
  std::map<std::string, int> ran;
  for (const auto& e : fs::directory_iterator(slurm / "slurm"))
    if (e.path().filename().string().rfind("task_", 0) == 0) {
      std::istringstream lines(test::read_text(e.path()));
      for (std::string line; std::getline(lines, line);)
        if (line.rfind("sweep point ", 0) == 0) ++ran[line.substr(12, line.find(':') - 12)];
    }
  const Json sweep = read_json(slurm / "sweep.json");
  CHECK(sweep["counts"]["done"] == kPoints);
  CHECK(ran.size() == kPoints);
  for (const Json& p : sweep["points"]) {
    INFO(p["id"]);
    CHECK(ran[p["id"].get<std::string>()] == 1);
    CHECK(test::read_text(slurm / "points" / p["id"].get<std::string>() / "log.csv") ==
          test::read_text(local / "points" / p["id"].get<std::string>() / "log.csv"));
  }
  CHECK(csv_without_run_columns(test::read_text(slurm / "sweep.csv")) ==
        csv_without_run_columns(test::read_text(local / "sweep.csv")));
  CHECK(comparable(sweep) == comparable(read_json(local / "sweep.json")));

  // A rerun submits only what is not done: two points lost, one array of one task for both.
  fs::remove(slurm / "points" / sweep["points"][17]["id"].get<std::string>() / "point.json");
  fs::remove(slurm / "points" / sweep["points"][123]["id"].get<std::string>() / "point.json");
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", slurm.string(), "--backend", "slurm", "--wait", "--time-min", "5"}, dir,
                      &err, cluster.env()) == kExitOk);
  CHECK(err.find("198 already done, 2 to run") != std::string::npos);
  CHECK(test::read_text(slurm / "slurm" / "array_0.tasks") == "17 123\n");
  CHECK_FALSE(fs::exists(slurm / "slurm" / "array_1.tasks"));
  CHECK(read_json(slurm / "sweep.json")["counts"]["done"] == kPoints);
  CHECK(cluster.stop() == 0);
  WARN("200-point plan: local pool " << local_s << " s; slurm (start, submit, wait, aggregate) " << slurm_s << " s; whole case "
                                     << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s");
}

TEST_CASE("slurm batches: the site's limits are read from scontrol, a plan is cut into arrays of batched tasks by the "
          "documented rule, each point once",
          "[sweep]") {
  const app::SlurmSiteLimits site =
      app::parse_slurm_limits("Configuration data as of 2026-12-20T21:00:00\nMaxArraySize            = 10\n"
                              "MaxJobCount             = 500\nMaxStepCount            = 40000\n");
  CHECK(site.max_array_size == 10);
  CHECK(site.max_job_count == 500);
  const app::SlurmSiteLimits defaults = app::parse_slurm_limits("AccountingStorageType   = accounting_storage/none\n");
  CHECK(defaults.max_array_size == 1001);
  CHECK(defaults.max_job_count == 10000);

  auto range = [](int n) {
    std::vector<int> v(n);
    for (int i = 0; i < n; ++i) v[i] = i;
    return v;
  };
  auto each_once = [](const app::SlurmBatches& b, const std::vector<int>& todo, int max_array_size) {
    std::vector<int> seen;
    for (const auto& array : b.arrays) {
      CHECK(static_cast<int>(array.size()) <= max_array_size);
      for (const auto& task : array) {
        CHECK(static_cast<int>(task.size()) <= b.points_per_task);
        seen.insert(seen.end(), task.begin(), task.end());
      }
    }
    CHECK(seen == todo);
  };
  app::SlurmOptions options;  // points_per_task unset, time_min 30
  {
    // 200 points of a 0.05 s stand (estimated 5 ms each): the overhead asks for big batches, the parallelism
    // rule keeps 64 tasks or more: 4 points a task, 50 tasks in 5 arrays of 10.
    const auto todo = range(200);
    const app::SlurmBatches b = app::slurm_batches(todo, options, site, 0.005, "many.yaml");
    CHECK(b.points_per_task == 4);
    CHECK(b.tasks() == 50);
    CHECK(b.arrays.size() == 5);
    each_once(b, todo, 10);
  }
  {
    // docs/guides/slurm.md's study: 100,000 points of 0.45 s (a 5 s trot) on MaxArraySize 1001 and MaxJobCount
    // 10000: the 1 s task overhead within 5 % of a task: 45 points a task, 2223 tasks, 3 arrays.
    const app::SlurmSiteLimits real{1001, 10000};
    const auto todo = range(100000);
    const app::SlurmBatches b = app::slurm_batches(todo, options, real, 0.45, "study.yaml");
    CHECK(b.points_per_task == 45);
    CHECK(b.tasks() == 2223);
    CHECK(b.arrays.size() == 3);
    CHECK(b.arrays.back().size() == 2223 - 2 * 1001);
    each_once(b, todo, 1001);
    // A per-user queue limit of 1000 tasks: 100 points a task, one array.
    app::SlurmOptions limited = options;
    limited.max_queued_tasks = 1000;
    const app::SlurmBatches l = app::slurm_batches(todo, limited, real, 0.45, "study.yaml");
    CHECK(l.points_per_task == 100);
    CHECK(l.arrays.size() == 1);
    // One point a task would queue 100,000 tasks: refused, naming the key and the batch that fits.
    app::SlurmOptions one = options;
    one.points_per_task = 1;
    try {
      app::slurm_batches(todo, one, real, 0.45, "study.yaml");
      FAIL("expected an InputError");
    } catch (const InputError& e) {
      const std::string what = e.what();
      CHECK(what.find("study.yaml") != std::string::npos);
      CHECK(what.find("slurm.points_per_task") != std::string::npos);
      CHECK(what.find("points_per_task >= 20") != std::string::npos);
    }
  }
  {
    // Long points (60 s) are not batched; a resume's scattered indices keep their order.
    const std::vector<int> todo = {3, 7, 8, 9, 41};
    const app::SlurmBatches b = app::slurm_batches(todo, options, site, 60.0, "resume.yaml");
    CHECK(b.points_per_task == 1);
    each_once(b, todo, 10);
    app::SlurmOptions given = options;
    given.points_per_task = 2;
    const app::SlurmBatches g = app::slurm_batches(todo, given, site, 60.0, "resume.yaml");
    REQUIRE(g.arrays.size() == 1);
    CHECK(g.arrays[0] == std::vector<std::vector<int>>{{3, 7}, {8, 9}, {41}});
  }
}

TEST_CASE("sweep: points write no report.html unless the sweep file says report: true; quadsim report writes one on "
          "demand and the aggregate links it; logs and summaries are the same either way",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_report_on_demand");
  const fs::path quiet_file = dir / "no_report.yaml", loud_file = dir / "report.yaml";
  const std::string body = "base: " + kStand + "\nset: [duration_s=0.5]\naxes: [{key: stand.kp_Nm_per_rad, values: [[200, 200, 200]]}]\n"
                           "seeds: 2\nmetrics: [fell]\n";
  test::write_text(quiet_file, body);
  test::write_text(loud_file, body + "report: true\n");
  const fs::path quiet = dir / "quiet", loud = dir / "loud";
  REQUIRE(run_quadsim({"sweep", quiet_file.string(), "--out", quiet.string(), "--quiet"}, dir) == kExitOk);
  REQUIRE(run_quadsim({"sweep", loud_file.string(), "--out", loud.string(), "--quiet"}, dir) == kExitOk);
  const Json sweep = read_json(quiet / "sweep.json");
  REQUIRE(sweep["points"].size() == 2);
  for (const Json& p : sweep["points"]) {
    const std::string id = p["id"];
    INFO(id);
    CHECK_FALSE(fs::exists(quiet / "points" / id / "report.html"));
    CHECK(fs::exists(loud / "points" / id / "report.html"));
    CHECK(test::read_text(quiet / "points" / id / "log.csv") == test::read_text(loud / "points" / id / "log.csv"));
    Json a = read_json(quiet / "points" / id / "summary.json"), b = read_json(loud / "points" / id / "summary.json");
    CHECK(a["report_wall_s"].get<double>() < b["report_wall_s"].get<double>());
    for (const char* k : {"report_wall_s", "wall_time_s", "real_time_factor", "config_path"}) {
      a.erase(k);
      b.erase(k);
    }
    CHECK(a == b);
  }
  // The sweep's page says how to get a point's page where its link would be.
  const std::string page = test::read_text(quiet / "sweep_report.html");
  CHECK(page.find("quadsim report " + (quiet / "points").string()) != std::string::npos);
  CHECK(page.find("\"has_report\":false") != std::string::npos);
  CHECK(page.find("\"has_report\":true") == std::string::npos);
  const std::string first = sweep["points"][0]["id"];
  REQUIRE(run_quadsim({"report", (quiet / "points" / first).string()}, dir) == kExitOk);
  CHECK(fs::exists(quiet / "points" / first / "report.html"));
  REQUIRE(run_quadsim({"sweep", "aggregate", quiet.string(), "--quiet"}, dir) == kExitOk);
  const std::string relinked = test::read_text(quiet / "sweep_report.html");
  CHECK(relinked.find("\"has_report\":true") != std::string::npos);
  CHECK(relinked.find("\"has_report\":false") != std::string::npos);
}

TEST_CASE("sweep: no sbatch on PATH is one clear line, exit 7", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_nosbatch");
  const fs::path file = write_stand_sweep(dir);
  std::string err;
  CHECK(run_quadsim({"sweep", file.string(), "--out", (dir / "out").string(), "--backend", "slurm", "--time-min", "5"}, dir,
                &err, {"PATH=" + dir.string()}) == kExitSlurmFailed);
  CHECK(err.find("sbatch not found on PATH") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
  // A Slurm time limit shorter than the point timeout would let Slurm kill what the sweep should record.
  CHECK(run_quadsim({"sweep", file.string(), "--out", (dir / "out").string(), "--backend", "slurm", "--time-min", "2"}, dir,
                    &err) == kExitBadInput);
  CHECK(err.find("slurm.time_min") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "out"));
}

// Issue 15.7, through the same binary: a run shows its progress on stderr, --quiet says nothing
// there (the closing line naming report.html is stdout's: tests/app/cli_words_test.cc), and
// render-figures writes only the strip it is asked for.
TEST_CASE("a run's progress is on stderr, --quiet is silent, render-figures writes only the strip", "[cli][outputs]") {
  const fs::path dir = test::scratch_dir("run_outputs");
  std::string err;
  REQUIRE(run_quadsim({"run", kStand, "--duration", "0.5", "--out", (dir / "loud").string()}, dir, &err) == kExitOk);
  CHECK(err.find("writing report.html") != std::string::npos);
  REQUIRE(run_quadsim({"run", kStand, "--duration", "0.5", "--out", (dir / "quiet").string(), "--quiet"}, dir, &err) == kExitOk);
  CHECK(err.empty());
  const fs::path strips = dir / "strips";
  REQUIRE(run_quadsim({"render-figures", kStand, "--times", "0.1", "0.2", "--strip", (strips / "s.png").string()}, dir) ==
          kExitOk);
  std::vector<std::string> written;
  for (const auto& e : fs::recursive_directory_iterator(strips)) written.push_back(e.path().filename().string());
  CHECK(written == std::vector<std::string>{"s.png"});
}

// Issue 22: no sweep result silently wrong.
namespace {

// A sweep file in dir: two stand gains, one seed, short points.
fs::path write_small_sweep(const fs::path& dir, const std::string& extra = "", const std::string& duration = "0.5") {
  const fs::path file = dir / "small.yaml";
  test::write_text(file, "base: " + kStand + "\n"
                         "set: [duration_s=" + duration + "]\n"
                         "axes:\n"
                         "  - key: stand.kp_Nm_per_rad\n"
                         "    values: [[100, 100, 100], [200, 200, 200]]\n"
                         "metrics: [base_height_mean_m, fell]\n"
                         "success: \"fell == false\"\n"
                         "timeout_s: 120\n" + extra);
  return file;
}

// A process's parent pid and state letter from /proc/<pid>/stat; nullopt once it is gone.
struct ProcStat {
  int ppid = 0;
  char state = '?';
};
std::optional<ProcStat> proc_stat(int pid) {
  const std::string text = test::read_text(fs::path("/proc") / std::to_string(pid) / "stat");
  const auto close = text.rfind(')');
  if (text.empty() || close == std::string::npos) return std::nullopt;
  std::istringstream in(text.substr(close + 2));
  ProcStat s;
  in >> s.state >> s.ppid;
  return s;
}

// Alive: running or asleep, not gone and not a zombie waiting for a reaper.
bool alive(int pid) {
  const auto s = proc_stat(pid);
  return s && s->state != 'Z' && s->state != 'X';
}

// The live children of pid whose command line contains `what` ("" for any).
std::vector<int> children_of(int pid, const std::string& what = "") {
  std::vector<int> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const int child = std::stoi(name);
    const auto s = proc_stat(child);
    if (!s || s->ppid != pid || !alive(child)) continue;
    if (!what.empty() && test::read_text(e.path() / "cmdline").find(what) == std::string::npos) continue;
    found.push_back(child);
  }
  return found;
}

// Every leaf of a JSON object as a dotted path (objects recursed, arrays and scalars leaves).
void leaves(const Json& j, const std::string& prefix, std::map<std::string, Json>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) leaves(v, path, out);
    else out[path] = v;
  }
}

}  // namespace

TEST_CASE("summary schema: every scenario kind's summary.json has exactly the declared keys, of the declared types",
          "[sweep][schema]") {
  const fs::path dir = test::scratch_dir("summary_schema");
  struct Kind {
    app::ScenarioKind kind;
    std::string config;
    std::vector<std::string> args;
  };
  // Plots on, so the keys written only with plots are there too.
  const std::vector<Kind> kinds = {
      {app::ScenarioKind::kStand, "configs/stand.yaml", {"--duration", "0.3"}},
      {app::ScenarioKind::kLocomotion, "configs/trot.yaml", {"--duration", "0.3"}},
      {app::ScenarioKind::kSwingLeg, "configs/swing_leg.yaml", {"--duration", "0.3"}},
  };
  for (const Kind& k : kinds) {
    INFO(k.config);
    const fs::path out = dir / fs::path(k.config).stem();
    std::vector<std::string> args = {"run", (test::source_dir() / k.config).string(), "--out", out.string(), "--quiet"};
    args.insert(args.end(), k.args.begin(), k.args.end());
    REQUIRE(run_quadsim(args, dir) == kExitOk);
    std::map<std::string, Json> real;
    leaves(read_json(out / "summary.json"), "", real);
    std::map<std::string, app::SummaryType> declared;
    for (const app::SummaryKey& key : app::summary_keys(k.kind)) declared[std::string(key.path)] = key.type;
    // A null leaf may stand for an object the schema declares inside (slurm without Slurm).
    auto null_parent = [&](const std::string& path) {
      for (const auto& [p, v] : real)
        if (v.is_null() && path.rfind(p + ".", 0) == 0) return true;
      return false;
    };
    for (const auto& [path, value] : real) {
      INFO("written, not declared: " << path << " = " << value.dump());
      const auto d = declared.find(path);
      if (d != declared.end()) {
        CHECK((value.is_null() || app::summary_type_matches(d->second, value)));
      } else {
        CHECK(value.is_null());
        const std::string prefix = path + ".";  // clang 14 cannot capture a structured binding
        CHECK(std::any_of(declared.begin(), declared.end(),
                          [&prefix](const auto& kv) { return kv.first.rfind(prefix, 0) == 0; }));
      }
    }
    for (const auto& [path, type] : declared) {
      INFO("declared, not written: " << path);
      CHECK((real.count(path) == 1 || null_parent(path)));
    }
  }
}

TEST_CASE("sweep: a metric, plot metric or criterion key that the scenario's summary lacks is refused before anything runs, "
          "with a did-you-mean",
          "[sweep][schema]") {
  const fs::path dir = test::scratch_dir("sweep_metric_schema");
  struct Case {
    const char* what;
    std::string body;
    std::vector<std::string> expected;
  };
  const std::string axis = "axes: [{key: duration_s, values: [0.2]}]\n";
  const std::vector<Case> cases = {
      {"misspelled metric", axis + "metrics: [base_height_mean_mm]\n",
       {"metrics", "'base_height_mean_mm' is not a key of a stand summary", "did you mean 'base_height_mean_m'?"}},
      {"a locomotion metric on a stand", axis + "metrics: [vx_mean_mps]\n", {"metrics", "'vx_mean_mps'"}},
      {"misspelled nested metric", axis + "metrics: [video.fsp]\n", {"metrics", "did you mean 'video.fps'?"}},
      {"misspelled plot metric", axis + "metrics: [fell]\nplots: {metric: max_tlit_rad}\n",
       {"plots.metric", "did you mean 'max_tilt_rad'?"}},
      {"misspelled criterion key", axis + "success: \"fel == false and max_tilt_rad < 0.3\"\n",
       {"success", "key 'fel'", "did you mean 'fell'?"}},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    check_sweep_refused(dir, c.body, c.expected, true);
  }
  // Real keys pass: nested ones, into arrays, objects whole.
  const fs::path good = dir / "good.yaml";
  test::write_text(good, "base: " + kStand + "\n" + axis +
                             "metrics: [base_height_mean_m, video.fps, video.snapshots.0, slurm.array_task_id]\n"
                             "success: \"not fell and max_tilt_rad < 0.3\"\n");
  CHECK(run_quadsim({"sweep", good.string(), "--dry-run"}, dir) == kExitOk);
}

TEST_CASE("sweep: a plan larger than max_points is refused at once with its size; max_points and --max-points raise it",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_limit");
  const fs::path file = dir / "huge.yaml";
  // 1000^3 x 2 seeds: expanded, it would be 2e9 points (the planner once grew to 2.7 GB on 1e9).
  test::write_text(file, "base: " + kStand + "\naxes:\n"
                         "  - {key: duration_s, range: {from: 1, to: 2, count: 1000}}\n"
                         "  - {key: log.rate_hz, range: {from: 10, to: 100, count: 1000}}\n"
                         "  - {key: evaluation.settle_s, range: {from: 0.1, to: 0.5, count: 1000}}\n"
                         "seeds: 2\n");
  // Refused from the sizes alone: well inside this, where expanding would take minutes.
  constexpr double kRefusedWithin_s = 20.0;
  const auto start = std::chrono::steady_clock::now();
  std::string err;
  CHECK(run_quadsim({"sweep", file.string(), "--dry-run"}, dir, &err) == kExitBadInput);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < kRefusedWithin_s);
  const std::string line = one_line_error(err);
  CHECK(line.find('\n') == std::string::npos);
  CHECK(line.find("2000000000 points (1000 x 1000 x 1000 x 2 seeds)") != std::string::npos);
  CHECK(line.find("limit of 100000") != std::string::npos);
  CHECK(line.find("--max-points") != std::string::npos);

  // A limit below a small plan refuses it; the key and the flag raise it.
  const fs::path small = dir / "small.yaml";
  const std::string body = "base: " + kStand + "\naxes: [{key: duration_s, values: [0.1, 0.2]}]\nseeds: 2\n";
  test::write_text(small, body + "max_points: 3\n");
  CHECK(run_quadsim({"sweep", small.string(), "--dry-run"}, dir, &err) == kExitBadInput);
  CHECK(err.find("4 points (2 x 2 seeds), more than the limit of 3") != std::string::npos);
  CHECK(run_quadsim({"sweep", small.string(), "--dry-run", "--max-points", "4"}, dir) == kExitOk);
  test::write_text(small, body + "max_points: 4\n");
  CHECK(run_quadsim({"sweep", small.string(), "--dry-run"}, dir) == kExitOk);
  CHECK(run_quadsim({"sweep", small.string(), "--dry-run", "--max-points", "3"}, dir, &err) == kExitBadInput);
  CHECK(err.find("--max-points") != std::string::npos);
}

TEST_CASE("sweep: kill -9 of the sweep takes its running points with it, and a resume runs at once", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_orphans");
  const fs::path file = dir / "long.yaml";
  // Two 300 s stands (~15 s of wall time each) that the resume cuts short at its 3 s timeout.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: stand.kp_Nm_per_rad, values: [[100, 100, 100], [200, 200, 200]]}]\n"
                         "set: [duration_s=300]\ntimeout_s: 3\n");
  const fs::path out = dir / "out";
  std::vector<int> workers;
  {
    QuadsimProcess p({"sweep", file.string(), "--out", out.string(), "--jobs", "2"}, dir);
    REQUIRE(p.started());
    REQUIRE(test::wait_until([&] { return children_of(p.pid()).size() == 2; }, 30.0));
    workers = children_of(p.pid());
    ::kill(p.pid(), SIGKILL);
    CHECK(WIFSIGNALED(p.wait()));
  }
  // Gone at once (SIGKILL from the kernel), not after their 15 s.
  constexpr double kWorkersGoneWithin_s = 2.0;
  CHECK(test::wait_until([&] { return std::none_of(workers.begin(), workers.end(), alive); }, kWorkersGoneWithin_s));
  std::string err;
  CHECK(run_quadsim({"sweep", file.string(), "--out", out.string(), "--resume"}, dir, &err) == kExitOk);
  INFO(err);
  CHECK(err.find("0 already done, 2 to run") != std::string::npos);
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["counts"]["done"] == 2);
  CHECK(sweep["points"][0]["status"] == "timeout");
}

TEST_CASE("sweep: one worker runs successive trot points, each the same bits as its plain run", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_worker_reuse");
  const fs::path file = dir / "trots.yaml";
  const std::string trot = (test::source_dir() / "configs/trot.yaml").string();
  // MPC, contacts and the estimator: what a process that ran points before could carry into the next.
  test::write_text(file, "base: " + trot + "\nset: [duration_s=1.5, locomotion.plots=false, estimation.velocity_noise_mps=0.01]\n"
                         "axes: [{key: 'locomotion.commands[1].vx_mps', values: [0.3, 0.8]}]\nseeds: 2\n");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--jobs", "1", "--quiet"}, dir) == kExitOk);
  const Json plan = read_json(out / "plan.json");
  REQUIRE(plan["points"].size() == 4);
  std::set<int> pids;
  for (const Json& point : plan["points"]) {
    const std::string id = point["id"];
    INFO(id);
    const Json record = read_json(out / "points" / id / "point.json");
    CHECK(record["status"] == "ok");
    pids.insert(record["pid"].get<int>());
    std::vector<std::string> args = {"run", trot, "--out", (dir / ("plain_" + id)).string(), "--quiet"};
    for (const auto& o : point["overrides"]) {
      args.push_back("--set");
      args.push_back(o.get<std::string>());
    }
    REQUIRE(run_quadsim(args, dir) == kExitOk);
    CHECK(test::read_text(dir / ("plain_" + id) / "log.csv") == test::read_text(out / "points" / id / "log.csv"));
  }
  // One process ran them one after another.
  CHECK(pids.size() == 1);
}

TEST_CASE("sweep: a worker hands over to a fresh one after 64 points", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_worker_handover");
  const fs::path file = dir / "many.yaml";
  // 66 very short stands (seeds of one point), one worker.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [0.01]}]\nseeds: 66\n");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--jobs", "1", "--quiet"}, dir) == kExitOk);
  const Json plan = read_json(out / "plan.json");
  REQUIRE(plan["points"].size() == 66);
  std::vector<int> pids;
  for (const Json& point : plan["points"])
    pids.push_back(read_json(out / "points" / point["id"].get<std::string>() / "point.json")["pid"].get<int>());
  CHECK(std::count(pids.begin(), pids.end(), pids.front()) == 64);
  CHECK(pids[64] != pids.front());
  CHECK(pids[65] == pids[64]);
}

TEST_CASE("sweep: a point whose process is killed is recorded crashed, and the next point runs in a fresh worker",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_worker_killed");
  const fs::path file = dir / "stands.yaml";
  // A 300 s stand (~15 s of wall time) to kill, then a 1 s one.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [300, 1]}]\n");
  const fs::path out = dir / "out";
  QuadsimProcess p({"sweep", file.string(), "--out", out.string(), "--jobs", "1"}, dir);
  REQUIRE(p.started());
  REQUIRE(test::wait_until([&] { return children_of(p.pid()).size() == 1; }, 30.0));
  const int worker = children_of(p.pid()).front();
  ::kill(worker, SIGKILL);
  CHECK(exit_code(p.wait()) == kExitOk);
  INFO(p.err());
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["points"][0]["status"] == "crashed");
  CHECK(sweep["points"][0]["reason"] == "killed by signal 9 (Killed)");
  CHECK(sweep["points"][1]["status"] == "ok");
  const Json second = read_json(out / "points" / sweep["points"][1]["id"].get<std::string>() / "point.json");
  CHECK(second["pid"] != worker);
}

TEST_CASE("sweep: a signal during the aggregation stops the plot script and the sweep exits 128 + signal", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_aggregate_signal");
  const fs::path file = write_small_sweep(dir, "", "0.2");
  const fs::path out = dir / "out";
  constexpr int kExitSigterm = 128 + SIGTERM;
  {
    QuadsimProcess p({"sweep", file.string(), "--out", out.string(), "--jobs", "1"}, dir);
    REQUIRE(p.started());
    // The plot script is the sweep's child only during the aggregation.
    REQUIRE(test::wait_until([&] { return !children_of(p.pid(), "plot_sweep.py").empty(); }, 60.0));
    ::kill(p.pid(), SIGTERM);
    CHECK(exit_code(p.wait()) == kExitSigterm);
    CHECK(p.err().find("interrupted by SIGTERM") != std::string::npos);
  }
  // The points are kept: the same plan resumes, runs nothing and plots.
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  CHECK(fs::exists(out / "sweep_success.png"));
  // `sweep aggregate` alone, the same.
  QuadsimProcess a({"sweep", "aggregate", out.string()}, dir);
  REQUIRE(a.started());
  REQUIRE(test::wait_until([&] { return !children_of(a.pid(), "plot_sweep.py").empty(); }, 60.0));
  ::kill(a.pid(), SIGTERM);
  CHECK(exit_code(a.wait()) == kExitSigterm);
}

TEST_CASE("sweep: a different plan into an existing sweep directory is refused, saying how to start afresh; the same plan "
          "resumes",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_other_plan");
  const fs::path file = write_small_sweep(dir, "", "0.2");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  const std::string plan = test::read_text(out / "plan.json");
  const std::string csv = test::read_text(out / "sweep.csv");
  // A plan of one point where there were two, a changed point, other metrics.
  const fs::path other_dir = dir / "other";
  fs::create_directories(other_dir);
  const fs::path one = other_dir / "one.yaml";
  test::write_text(one, "base: " + kStand + "\nset: [duration_s=0.2]\naxes: [{key: stand.kp_Nm_per_rad, values: [[100, 100, 100]]}]\n"
                        "metrics: [base_height_mean_m, fell]\nsuccess: \"fell == false\"\ntimeout_s: 120\n");
  const fs::path changed = write_small_sweep(other_dir, "", "0.3");
  const fs::path metrics = other_dir / "metrics.yaml";
  test::write_text(metrics, test::read_text(file) + "plots: {metric: fell}\n");
  for (const auto& [other, expected] : std::vector<std::pair<fs::path, std::string>>{
           {one, "2 points there, 1 here"}, {changed, "point 0 is 0000-"}, {metrics, "plot_metric \"\" there, \"fell\" here"}}) {
    INFO(other);
    std::string err;
    CHECK(run_quadsim({"sweep", other.string(), "--out", out.string()}, dir, &err) == kExitBadInput);
    const std::string line = one_line_error(err);
    CHECK(line.find('\n') == std::string::npos);
    CHECK(line.find("holds another sweep's plan") != std::string::npos);
    CHECK(line.find(expected) != std::string::npos);
    CHECK(line.find("rm -r '" + out.string() + "'") != std::string::npos);
    // Nothing replaced.
    CHECK(test::read_text(out / "plan.json") == plan);
    CHECK(test::read_text(out / "sweep.csv") == csv);
  }
  // The same plan, from a copy of the file elsewhere: resumes, runs nothing.
  const fs::path copy = other_dir / "copy.yaml";
  fs::copy_file(file, copy, fs::copy_options::overwrite_existing);
  std::string err;
  CHECK(run_quadsim({"sweep", copy.string(), "--out", out.string(), "--resume"}, dir, &err) == kExitOk);
  CHECK(err.find("2 already done, 0 to run") != std::string::npos);
  REQUIRE(run_quadsim({"sweep", "aggregate", out.string(), "--quiet"}, dir) == kExitOk);
  CHECK(read_json(out / "sweep.json")["points"].size() == 2);
}

TEST_CASE("sweep: a point whose summary.json or point.json is cut, deleted or not JSON is reported damaged with the reason, "
          "and the next sweep runs it again",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_damaged");
  const fs::path file = write_small_sweep(dir, "", "0.2");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  const Json before = read_json(out / "sweep.json");
  const fs::path point = out / "points" / before["points"][1]["id"].get<std::string>();
  struct Case {
    const char* what;
    std::function<void()> damage;
    std::string reason;
  };
  const std::string summary = test::read_text(point / "summary.json");
  const std::vector<Case> cases = {
      {"summary cut", [&] { test::write_text(point / "summary.json", summary.substr(0, summary.size() / 2)); },
       "summary.json is not valid JSON"},
      {"summary deleted", [&] { fs::remove(point / "summary.json"); }, "summary.json is missing"},
      {"summary not JSON", [&] { test::write_text(point / "summary.json", "garbage\n"); }, "summary.json is not valid JSON"},
      {"point.json cut", [&] { test::write_text(point / "point.json", "{\"index\": 1, \"hash\""); }, "point.json is not valid JSON"},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    c.damage();
    std::string err;
    REQUIRE(run_quadsim({"sweep", "aggregate", out.string()}, dir, &err) == kExitOk);
    const Json sweep = read_json(out / "sweep.json");
    const Json& row = sweep["points"][1];
    CHECK(row["status"] == "damaged");
    CHECK(row["success"] == false);
    CHECK(row["reason"].get<std::string>().find(c.reason) != std::string::npos);
    CHECK(sweep["counts"]["done"] == 1);
    CHECK(sweep["counts"]["damaged"] == 1);
    CHECK(err.find("warning: point " + row["id"].get<std::string>() + " is damaged: " + c.reason) != std::string::npos);
    CHECK(test::read_text(out / "sweep.csv").find(",damaged,") != std::string::npos);
    // The resume runs it again, alone, and the table is whole again.
    REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--resume"}, dir, &err) == kExitOk);
    CHECK(err.find("1 already done, 1 to run") != std::string::npos);
    CHECK(comparable(read_json(out / "sweep.json")) == comparable(before));
  }
}

TEST_CASE("sweep aggregate: a point.json or summary.json of the wrong shape or field type is one line naming file and key, "
          "exit 2",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_wrong_types");
  const fs::path file = write_small_sweep(dir, "", "0.2");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  const Json sweep = read_json(out / "sweep.json");
  const fs::path point = out / "points" / sweep["points"][0]["id"].get<std::string>();
  const Json summary = read_json(point / "summary.json");
  const Json record = read_json(point / "point.json");
  struct Case {
    const char* what;
    fs::path file;
    Json content;
    std::vector<std::string> expected;
  };
  Json fell_yes = summary;
  fell_yes["fell"] = "yes";
  Json height_list = summary;
  height_list["base_height_mean_m"] = Json::array({1, 2});
  Json exit_text = record;
  exit_text["exit_code"] = "0";
  Json status_number = record;
  status_number["status"] = 3;
  const std::vector<Case> cases = {
      {"fell: \"yes\"", point / "summary.json", fell_yes, {"summary.json: fell: value \"yes\", expected a bool"}},
      {"a list for a number", point / "summary.json", height_list, {"summary.json: base_height_mean_m: value [1,2], expected a number"}},
      {"an array at the top of summary.json", point / "summary.json", Json::array({summary}), {"summary.json: (top)", "expected an object"}},
      {"an array at the top of point.json", point / "point.json", Json::array({record}), {"point.json: (top)", "expected an object"}},
      {"exit_code as text", point / "point.json", exit_text, {"point.json: exit_code: value \"0\", expected an integer"}},
      {"status a number", point / "point.json", status_number, {"point.json: status: value 3"}},
      {"plan.json points not a list", out / "plan.json", Json{{"points", 3}}, {"plan.json: "}},
  };
  const std::string plan = test::read_text(out / "plan.json");
  for (const auto& c : cases) {
    INFO(c.what);
    const std::string original = test::read_text(c.file);
    test::write_text(c.file, c.content.dump(1));
    std::string err;
    CHECK(run_quadsim({"sweep", "aggregate", out.string()}, dir, &err) == kExitBadInput);
    const std::string line = one_line_error(err);
    CHECK(line.find('\n') == std::string::npos);
    CHECK(line.rfind("quadsim: error: " + c.file.string(), 0) == 0);
    for (const auto& e : c.expected) CHECK(line.find(e) != std::string::npos);
    test::write_text(c.file, original);
  }
  CHECK(run_quadsim({"sweep", "aggregate", out.string(), "--quiet"}, dir) == kExitOk);
}

TEST_CASE("sweep: --resume runs again a point that failed for the machine's reasons (its output could not be written)",
          "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_machine_failure");
  const fs::path file = write_small_sweep(dir, "", "0.2");
  const fs::path out = dir / "out";
  const app::SweepPlan plan = app::load_sweep(file);
  // A directory where the point's log.csv goes: its run cannot write it (exit 6), as on a full disk.
  const fs::path blocked = out / "points" / plan.points[1].id() / "log.csv";
  fs::create_directories(blocked);
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  CHECK(read_json(out / "sweep.json")["points"][1]["status"] == "output_failed");
  fs::remove_all(blocked);  // the disk freed
  std::string err;
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--resume"}, dir, &err) == kExitOk);
  CHECK(err.find("1 already done, 1 to run, 1 of them again: failed for the machine's reasons") != std::string::npos);
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["points"][1]["status"] == "ok");
  CHECK(sweep["counts"]["succeeded"] == 2);
}

TEST_CASE("sweep: every point's outputs stay inside its own folder, checked before anything runs", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_outputs_inside");
  struct Case {
    const char* what;
    std::string body;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"absolute video.file", "set: [video.enabled=true, video.file=" + (dir / "same.mp4").string() +
                                   "]\naxes: [{key: duration_s, values: [0.2, 0.3]}]\n",
       {"base / set", "video.file", "absolute path: every point would write the same file"}},
      {"escaping axis value", "axes: [{key: video.file, values: [v.mp4, ../../../x.mp4]}]\nset: [video.enabled=true]\n",
       {"axes[0] (video.file) value ../../../x.mp4", "leaves the point's folder"}},
      {"escaping frames_dir", "axes: [{key: video.frames_dir, values: [frames, ../frames]}]\n",
       {"axes[0] (video.frames_dir) value ../frames", "leaves the point's folder"}},
      {"absolute file only with video on: the combination", "axes: [{key: video.file, values: [v.mp4, /tmp/x.mp4]}, "
                                                             "{key: video.enabled, values: [false, true]}]\n",
       {"point 3", "video.file", "absolute path"}},
  };
  for (const auto& c : cases) {
    INFO(c.what);
    check_sweep_refused(dir, c.body, c.expected, true);
  }
  CHECK_FALSE(fs::exists(dir / "same.mp4"));
}

TEST_CASE("sweep point: a plan.json point id that is not its index and hash is refused, nothing written outside", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_point_id");
  const fs::path file = write_small_sweep(dir, "", "0.2");
  const fs::path out = dir / "sweep";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  Json plan = read_json(out / "plan.json");
  const std::string good = plan["points"][0]["id"];
  const std::vector<std::string> bad_ids = {"../../escaped", "0000-" + plan["points"][1]["hash"].get<std::string>(),
                                           "0001-" + good.substr(5)};
  for (const std::string& bad : bad_ids) {
    INFO(bad);
    plan["points"][0]["id"] = bad;
    test::write_text(out / "plan.json", plan.dump(1));
    std::string err;
    CHECK(run_quadsim({"sweep", "point", out.string(), "0"}, dir, &err) == kExitBadInput);
    const std::string line = one_line_error(err);
    CHECK(line.find('\n') == std::string::npos);
    CHECK(line.find("plan.json: points[0].id: value \"" + bad + "\", expected '" + good + "'") != std::string::npos);
    CHECK(run_quadsim({"sweep", "aggregate", out.string()}, dir, &err) == kExitBadInput);
  }
  CHECK_FALSE(fs::exists(dir / "escaped"));
  CHECK_FALSE(fs::exists(out / "escaped"));
}
