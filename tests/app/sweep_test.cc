// quadsim sweep (issue 14): the sweep file's expansion and checks, each point
// an isolated run, failed points as results, determinism across job counts,
// resume, aggregate, interruption, and the Slurm backend on a real
// single-node cluster (tests/app/slurm_cluster.h) that the test starts.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>

#include <cmath>
#include <map>
#include <set>

#include "app/summary.h"
#include "app/sweep.h"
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
    const fs::path file = dir / "bad.yaml";
    test::write_text(file, "base: " + kStand + "\n" + c.body);
    const fs::path out = dir / "out";
    std::string err;
    CHECK(run_quadsim({"sweep", file.string(), "--out", out.string()}, dir, &err) == kExitBadInput);
    const std::string line = one_line_error(err);
    CHECK(line.find('\n') == std::string::npos);
    CHECK(line.rfind("quadsim: error: " + file.string(), 0) == 0);
    for (const auto& e : c.expected) CHECK(line.find(e) != std::string::npos);
    CHECK_FALSE(fs::exists(out));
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

TEST_CASE("sweep: a point past its timeout is killed and recorded; the sweep goes on", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_timeout");
  const fs::path file = dir / "timeout.yaml";
  // A 300 s stand takes ~15 s of wall time; the 2 s point finishes well inside the timeout.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [2, 300]}]\ntimeout_s: 3\n");
  const fs::path out = dir / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, dir) == kExitOk);
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["points"][0]["status"] == "ok");
  CHECK(sweep["points"][1]["status"] == "timeout");
  CHECK(sweep["points"][1]["success"] == false);
  CHECK(sweep["points"][1]["reason"].get<std::string>().find("timeout of 3 s") != std::string::npos);
}

TEST_CASE("sweep: Ctrl-C stops the sweep, keeps finished points, and a re-run completes it", "[sweep]") {
  const fs::path dir = test::scratch_dir("sweep_sigint");
  const fs::path file = dir / "long.yaml";
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [1, 2, 3, 300]}]\n");
  const fs::path out = dir / "out";
  {
    QuadsimProcess p({"sweep", file.string(), "--out", out.string(), "--jobs", "1"}, dir);
    REQUIRE(p.started());
    // Wait until the 300 s point is running, then interrupt.
    const bool long_running = test::wait_until([&] { return p.err().find("3/4 points done") != std::string::npos; }, 120.0);
    REQUIRE(long_running);
    ::kill(p.pid(), SIGINT);
    CHECK(exit_code(p.wait()) == kExitSigint);
  }
  const Json sweep = read_json(out / "sweep.json");
  CHECK(sweep["counts"]["done"] == 3);
  CHECK(sweep["points"][3]["status"] == "interrupted");
  // The re-run (with a shorter last point: a new hash, so a new point) finishes without re-running the others.
  test::write_text(file, "base: " + kStand + "\naxes: [{key: duration_s, values: [1, 2, 3, 4]}]\n");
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
  CHECK(test::read_text(slurm / "slurm" / "sweep.sbatch").find("#SBATCH --array=0-7") != std::string::npos);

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

// Issue 15.7, through the same binary: a run ends by saying where its outputs are, --quiet says
// nothing on stderr, and render-figures writes only the strip it is asked for.
TEST_CASE("a run names its outputs on stderr, --quiet is silent, render-figures writes only the strip", "[cli][outputs]") {
  const fs::path dir = test::scratch_dir("run_outputs");
  std::string err;
  REQUIRE(run_quadsim({"run", kStand, "--duration", "0.5", "--out", (dir / "loud").string()}, dir, &err) == kExitOk);
  CHECK(err.find("quadsim: outputs in " + (dir / "loud").string() + ": report.html") != std::string::npos);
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
