#include "app/bench/bench.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <dlfcn.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app/config/config_io.h"
#include "app/config/data_dir.h"
#include "app/run/run.h"
#include "app/run/run_common.h"
#include "app/scenarios/mpc_recording.h"
#include "app/config/run_config.h"
#include "controllers/mpc/cpu_affinity.h"
#include "controllers/mpc/mpc_benchmark.h"
#include "controllers/locomotion/locomotion_controller.h"
#include "controllers/stand_controller.h"
#include "app/plant/quadruped_plant.h"
#include "app/plant/simulate.h"
#include "app/simulation/simulation_impl.h"
#include "sim/quadruped.h"
#include "sim/terrain.h"
#include "quadsim/simulation.h"

namespace quadsim::app {
namespace {

// Let the dropped robot land and settle before timing.
constexpr int kWarmupSteps = 1000;

struct NoCommand {
  Command at(double) const { return {}; }
};

// The plant's step and state read-out, timed one by one.
class TimedPlant {
 public:
  explicit TimedPlant(QuadrupedPlant& plant) : plant_(plant), state_(plant.state()) {}
  RobotState state() const { return state_; }
  std::optional<std::string> divergence(const RobotState& s) const { return plant_.divergence(s); }
  RobotState sense(const RobotState& truth) { return plant_.sense(truth); }
  void step(const RobotCommand& torques) {
    const auto t0 = std::chrono::steady_clock::now();
    plant_.step(torques);
    state_ = plant_.state();
    const auto t1 = std::chrono::steady_clock::now();
    step_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::vector<double> step_us;

 private:
  QuadrupedPlant& plant_;
  RobotState state_;
};

nlohmann::json time_standing(const std::filesystem::path& robot_yaml, bool feet_only, int steps) {
  RunConfig config;
  config.robot.path = robot_yaml;
  config.physics.feet_only_collision = feet_only;
  const std::unique_ptr<sim::Quadruped> quadruped = load_quadruped(config, sim::Terrain{});
  const sim::RobotConfig& robot = quadruped->config();
  QuadrupedPlant plant(*quadruped, {}, EstimationConfig{}, 0);
  StandController controller(robot.standing_pose_rad, StandGains{});
  reset_to_start(*quadruped, config, robot_yaml.string());  // toes on the ground, not 5.8 mm in
  TimedPlant timed(plant);
  using StandStep = Step<RobotState, Command, StandOutput>;
  simulate(timed, NoCommand{}, controller, kWarmupSteps + steps, std::span<Observer<StandStep>* const>());
  const std::vector<double> step_us(timed.step_us.begin() + kWarmupSteps, timed.step_us.end());
  double total_us = 0.0;
  for (double us : step_us) total_us += us;
  return {{"urdf", robot.urdf.path.string()},
          {"collision", feet_only ? "feet only" : "all shapes"},
          {"steps", steps},
          {"step_us_median", percentile(step_us, 0.5)},
          {"step_us_p99", percentile(step_us, 0.99)},
          {"real_time_factor", config.physics.dt_s * 1e6 * steps / total_us},
          {"base_height_m", timed.state().base.p_W.z()}};
}

}  // namespace

std::string malloc_library() {
  Dl_info info{};
  void* const symbol = dlsym(RTLD_DEFAULT, "malloc");
  if (symbol == nullptr || dladdr(symbol, &info) == 0 || info.dli_fname == nullptr) return "unknown";
  return std::filesystem::path(info.dli_fname).filename().string();
}

nlohmann::json bench_physics(int steps) {
  const std::filesystem::path data = data_dir();
  nlohmann::json out;
  out["benchmark"] = "physics: standing Laikago, 1 kHz, step + state read-out";
  out["project"] = time_standing(data / "robots/laikago/laikago.yaml", false, steps);
  out["project_feet_only"] = time_standing(data / "robots/laikago/laikago.yaml", true, steps);
  // The same, pinned to each CPU of the mask in turn (at most 8): a VM's CPUs
  // need not be equally fast, and every other figure depends on which one ran it.
  constexpr int kMaxCpusTimed = 8;
  nlohmann::json by_cpu = nlohmann::json::array();
  double fastest = std::numeric_limits<double>::infinity(), slowest = 0.0;
  for (int nth = 0; nth < std::min(mpc::usable_cpus(), kMaxCpusTimed); ++nth) {
    const mpc::ScopedSingleCpu pin(nth);
    if (!pin.pinned()) break;
    const double us = time_standing(data / "robots/laikago/laikago.yaml", false, steps)["step_us_median"].get<double>();
    by_cpu.push_back({{"cpu", sched_getcpu()}, {"step_us_median", us}});
    fastest = std::min(fastest, us);
    slowest = std::max(slowest, us);
  }
  out["project_by_cpu"] = by_cpu;
  out["cpu_speed_ratio"] = by_cpu.size() >= 2 ? nlohmann::json(slowest / fastest) : nlohmann::json(nullptr);
  const std::filesystem::path pybullet = pybullet_reference();
  if (!pybullet.empty()) {
    out["pybullet"] = time_standing(pybullet, false, steps);
    out["pybullet_feet_only"] = time_standing(pybullet, true, steps);
  } else {
    out["pybullet"] = "skipped: ../shared/robots/laikago-pybullet is absent (a source build's share/quadsim/reference)";
  }
  return out;
}

// An MPC benchmark report as JSON, field by field.
struct JsonFieldWriter {
  nlohmann::json& j;
  template <class T> void operator()(const char* key, const T& x) { j[key] = x; }
};
static nlohmann::json to_json(const mpc::MpcBenchmarkReport& report) {
  nlohmann::json j;
  JsonFieldWriter w{j};
  report.visit(w);
  return j;
}

// The trot `bench mpc` records: configs/trot.yaml's stand, then its trot at
// 0.5 m/s, on the robot given; the timed problems start with the trot.
constexpr const char* kMpcBenchConfig = "configs/trot.yaml";

nlohmann::json bench_mpc(int problems, const std::filesystem::path& robot_yaml) {
  const std::filesystem::path data = data_dir();
  const std::filesystem::path config_path = data / kMpcBenchConfig;
  const std::filesystem::path robot = robot_yaml.empty() ? data / "robots/laikago/laikago.yaml" : std::filesystem::absolute(robot_yaml);
  // The run as `quadsim run` loads it, synchronous (the problems in the loop's order), long enough.
  RunConfig config = load_run_config(config_path, {"robot=" + robot.string(), "locomotion.mpc.async=false"});
  const double trot_from_s = config.locomotion.gaits.back().t_s;
  config.duration_s = std::max(config.duration_s, trot_from_s + (problems + 1) / config.locomotion.controller.mpc_rate_hz);
  const mpc::MpcRecording recording = record_mpc_problems(config, config_path, trot_from_s, problems);
  nlohmann::json out = to_json(mpc::run_mpc_benchmark(recording, recording.params));
  out["benchmark"] = "mpc: condensed convex MPC on Ipopt, the problems of " + std::string(kMpcBenchConfig) +
                     "'s trot (locomotion loop, robot model), solved again in the loop's order";
  out["config"] = kMpcBenchConfig;
  out["robot_path"] = robot.string();
  // The same problems with Debian's MUMPS as Ipopt's linear solver, for the ratio.
  mpc::MpcParams with_mumps = recording.params;
  with_mumps.solver.tuning.linear_solver = mpc::LinearSolver::kMumps;
  const nlohmann::json mumps = to_json(mpc::run_mpc_benchmark(recording, with_mumps));
  out["mumps"] = {{"solve_ms_p50", mumps["solve_ms_p50"]},
                  {"solve_ms_p99", mumps["solve_ms_p99"]},
                  {"iterations_mean", mumps["iterations_mean"]},
                  {"fallbacks", mumps["fallbacks"]}};
  out["speedup_p50_vs_mumps"] = mumps["solve_ms_p50"].get<double>() / out["solve_ms_p50"].get<double>();
  out["speedup_p99_vs_mumps"] = mumps["solve_ms_p99"].get<double>() / out["solve_ms_p99"].get<double>();
  return out;
}

namespace {

// Thread CPU time, s: the loop's own thread, whatever else the machine runs.
double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
double wall_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The torques the loop applied, step by step, for the physics-alone replay.
class TorqueRecorder : public quadsim::Observer {
 public:
  bool on_step(const quadsim::State& truth, const quadsim::MotionCommand&) override {
    torques.push_back(truth.tau);
    positions.push_back(truth.base_position);
    return false;
  }
  std::vector<quadsim::Vector12> torques;
  std::vector<Eigen::Vector3d> positions;
};

// One trot: its start-up, its loop (CPU of the process: the loop's thread
// and, with async on, the MPC's worker), its finish (summary and report.html,
// after the loop) and the torques it applied.
struct TrotRound {
  double startup_cpu_s = 0.0, startup_wall_s = 0.0, loop_cpu_s = 0.0, loop_wall_s = 0.0, sim_s = 0.0;
  double finish_cpu_s = 0.0;
  quadsim::Value summary;
  std::shared_ptr<TorqueRecorder> recorder = std::make_shared<TorqueRecorder>();
};

TrotRound run_trot(const std::filesystem::path& config, const std::filesystem::path& robot, bool async,
                   double duration_s, const std::vector<std::string>& more_set = {}) {
  TrotRound r;
  quadsim::SimulationOptions o;
  o.set = {"robot=" + robot.string(), "duration_s=" + config::number_text(duration_s), "locomotion.plots=false",
           "video.enabled=false", std::string("locomotion.mpc.async=") + (async ? "true" : "false")};
  o.set.insert(o.set.end(), more_set.begin(), more_set.end());
  o.out = std::filesystem::temp_directory_path() / ("quadsim_bench_trot_" + std::to_string(::getpid()));
  std::filesystem::remove_all(o.out);
  const double cpu0 = process_cpu_s(), wall0 = wall_now_s();
  quadsim::Simulation sim(config, o);
  sim.add_observer(r.recorder);
  const double cpu1 = process_cpu_s(), wall1 = wall_now_s();
  // The loop alone: run() would also write the summary and report.html (finish).
  sim.run_until(sim.duration());
  const double cpu2 = process_cpu_s();
  r.loop_cpu_s = cpu2 - cpu1;
  r.loop_wall_s = wall_now_s() - wall1;
  r.startup_cpu_s = cpu1 - cpu0;
  r.startup_wall_s = wall1 - wall0;
  r.sim_s = sim.time();
  sim.finish();
  r.finish_cpu_s = process_cpu_s() - cpu2;
  r.summary = sim.summary();
  std::filesystem::remove_all(o.out);
  return r;
}

// The physics alone on the same robot and terrain: the trot's torques applied
// open loop from the same start. The physics is deterministic, so the replay
// repeats the trot's contacts and its work exactly (`replay_matches` checks
// every step's base position bit for bit). An observer sees each state before
// the step that follows it, so the torques it saw at step k + 1 are those of
// step k, and the last step's are not seen. Returns the thread CPU time per
// replayed simulated second, s/s.
double replay_physics(const std::filesystem::path& config, const std::filesystem::path& robot,
                      const TorqueRecorder& trot, bool& matches) {
  const RunConfig c = load_run_config(config, {"robot=" + robot.string()});
  const std::unique_ptr<sim::Quadruped> quadruped = load_quadruped(c, sim::build_terrain(c.terrain, c.seed));
  reset_to_start(*quadruped, c, config.string());
  const std::size_t steps = trot.torques.size() - 1;
  std::vector<RobotCommand> commands(steps);
  for (std::size_t k = 0; k < steps; ++k)
    for (Leg leg : kAllLegs)
      for (std::size_t j = 0; j < kJointsPerLeg; ++j)
        commands[k][index(leg)].tau[j] = trot.torques[k + 1][static_cast<int>(kJointsPerLeg * index(leg) + j)];
  std::vector<Vec3> positions(steps);
  const double cpu0 = thread_cpu_s();
  for (std::size_t k = 0; k < steps; ++k) {
    quadruped->step(commands[k]);
    positions[k] = quadruped->state().base.p_W;
  }
  const double cpu_s = thread_cpu_s() - cpu0;
  matches = true;
  for (std::size_t k = 0; k < steps; ++k) matches = matches && positions[k] == Vec3(trot.positions[k + 1]);
  return cpu_s / (static_cast<double>(steps) * c.physics.dt_s);
}

// Threads running or ready to run on the whole machine, this one included
// (procs_running of /proc/stat); -1 if it cannot be read.
long runnable_threads() {
  std::ifstream stat("/proc/stat");
  for (std::string key; stat >> key;) {
    if (key == "procs_running") {
      long n = -1;
      stat >> n;
      return n;
    }
  }
  return -1;
}

// Rounds of the sync trot, the async trot and the replay, interleaved so that
// the machine's drift falls on all three alike; medians.
constexpr int kTrotRounds = 3;

nlohmann::json trot_figures(const std::filesystem::path& config, const std::filesystem::path& robot,
                            double duration_s) {
  std::vector<double> sync_cpu, async_cpu, physics_cpu, sync_wall, async_wall, startup_cpu, startup_wall,
      finish_cpu, runnable_before_async;
  TrotRound last_sync, last_async;
  bool replay_matches = true;
  for (int round = 0; round < kTrotRounds; ++round) {
    TrotRound sync = run_trot(config, robot, false, duration_s);
    runnable_before_async.push_back(static_cast<double>(runnable_threads()));
    TrotRound async = run_trot(config, robot, true, duration_s);
    bool matches = false;
    physics_cpu.push_back(replay_physics(config, robot, *sync.recorder, matches));
    replay_matches = replay_matches && matches;
    sync_cpu.push_back(sync.loop_cpu_s / sync.sim_s);
    async_cpu.push_back(async.loop_cpu_s / async.sim_s);
    sync_wall.push_back(sync.loop_wall_s / sync.sim_s);
    async_wall.push_back(async.loop_wall_s / async.sim_s);
    startup_cpu.push_back(sync.startup_cpu_s);
    startup_wall.push_back(sync.startup_wall_s);
    finish_cpu.push_back(sync.finish_cpu_s);
    last_sync = std::move(sync);
    last_async = std::move(async);
  }
  const double ms = 1e3;
  const double loop = percentile(sync_cpu, 0.5), physics = percentile(physics_cpu, 0.5);
  // Wall time per part, from the loop's own clocks (app/plant/simulate.h); in the sync
  // loop one thread does everything, so these shares are its CPU's too.
  const quadsim::Value& t = last_sync.summary["wall_s_per_sim_s"];
  const quadsim::Value& ta = last_async.summary["wall_s_per_sim_s"];
  nlohmann::json j = {
      {"robot", robot.string()},
      {"sim_time_s", last_sync.sim_s},
      {"fell", last_sync.summary["fell"].as_bool() || last_async.summary["fell"].as_bool()},
      {"cpu_ms_per_sim_s", {{"loop", loop * ms}, {"physics_alone", physics * ms}, {"loop_async", percentile(async_cpu, 0.5) * ms}}},
      {"loop_to_physics_cpu_ratio", loop / physics},
      {"replay_matches", replay_matches},
      {"wall_ms_per_sim_s",
       {{"loop", percentile(sync_wall, 0.5) * ms},
        {"loop_async", percentile(async_wall, 0.5) * ms},
        {"physics", t["physics"].as_number() * ms},
        {"mpc", t["mpc"].as_number() * ms},
        {"swing_and_scheduling", (t["controller"].as_number() - t["mpc"].as_number()) * ms},
        {"observers", t["observers"].as_number() * ms},
        {"async_controller_including_wait", ta["controller"].as_number() * ms},
        {"async_mpc_on_second_thread", ta["mpc"].as_number() * ms}}},
      {"startup_cpu_ms", percentile(startup_cpu, 0.5) * ms},
      {"startup_wall_ms", percentile(startup_wall, 0.5) * ms},
      {"finish_cpu_ms", percentile(finish_cpu, 0.5) * ms},
      {"mpc_solve_ms_p50", last_sync.summary["mpc_solve_ms_p50"].as_number()},
      {"mpc_solve_ms_p99", last_sync.summary["mpc_solve_ms_p99"].as_number()},
      {"real_time_factor", 1.0 / percentile(sync_wall, 0.5)},
      {"real_time_factor_async", 1.0 / percentile(async_wall, 0.5)}};
  // Which case the async figures are: a core free for the worker (besides this
  // thread, nothing runnable) or not, from the machine's runnable threads
  // sampled right before each async round (median).
  const int cpus = mpc::usable_cpus();
  const double runnable = percentile(runnable_before_async, 0.5);
  const bool free_core = cpus >= 2 && runnable >= 0 && runnable < cpus;
  const double on_caller = last_async.summary["mpc_async_solves_on_caller"].as_number();
  const double on_worker = last_async.summary["mpc_async_solves_on_worker"].as_number();
  j["async_case"] = {{"usable_cpus", cpus},
                     {"runnable_threads_before_async_median", runnable},
                     {"second_core_free", free_core},
                     {"async_solves_on_caller_share_last_round", on_caller + on_worker > 0.0 ? on_caller / (on_caller + on_worker) : 0.0},
                     {"measured", free_core ? "a core free for the MPC worker" : "no core free: the worker competes"}};
  return j;
}

}  // namespace

namespace {

// Busy processes, one per CPU this process may use, while it lives: the
// case of a machine with no core free (they are forked children that spin,
// killed and reaped by pid when it is destroyed, and killed by the kernel
// should this process die first).
class CpuHogs {
 public:
  CpuHogs() {
    for (int i = 0; i < mpc::usable_cpus(); ++i) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() == 1) ::_exit(0);
        for (;;) __asm__ __volatile__("");  // spins until killed
      }
      if (pid > 0) pids_.push_back(pid);
    }
  }
  ~CpuHogs() {
    for (const pid_t pid : pids_) ::kill(pid, SIGKILL);
    for (const pid_t pid : pids_) ::waitpid(pid, nullptr, 0);
  }
  CpuHogs(const CpuHogs&) = delete;
  CpuHogs& operator=(const CpuHogs&) = delete;
  int count() const { return static_cast<int>(pids_.size()); }

 private:
  std::vector<pid_t> pids_;
};

constexpr double kMsPerS = 1e3;

// The async trot with the process pinned to one CPU (AsyncMpc then solves
// on the caller's thread): real-time factors of sync and async.
void measure_one_cpu(const std::filesystem::path& config, double duration_s, nlohmann::json& out) {
  for (const bool async : {false, true}) {
    RunOptions o;
    o.config_path = config;
    o.out_dir = std::filesystem::temp_directory_path() / "quadsim_bench_trot_one_cpu";
    o.progress = false;
    const RunConfig c = load_run_config(
        config, {"duration_s=" + std::to_string(duration_s), "locomotion.plots=false", "video.enabled=false",
                 std::string("locomotion.mpc.async=") + (async ? "true" : "false")});
    RunResult r;
    {
      const mpc::ScopedSingleCpu one_cpu;  // threads started meanwhile inherit it
      r = run_scenario(c, o);
    }
    out[async ? "one_cpu_async_real_time_factor" : "one_cpu_sync_real_time_factor"] = r.summary["real_time_factor"];
    std::filesystem::remove_all(o.out_dir);
  }
}

// A core free, by latency: sync and async at the default latency and at
// longer ones, interleaved over kTrotRounds rounds; wall time per simulated
// second and the share of sync's MPC time that async took off the loop's
// wall time ((sync - async) / sync's MPC). The worker overlaps the loop's
// thread only for the latency's steps, so a solve longer than their work is
// partly waited for.
nlohmann::json measure_core_free_by_latency(const std::filesystem::path& config, const std::filesystem::path& robot,
                                            double duration_s) {
  constexpr std::array<double, 3> kLatencies_s = {0.010, 0.015, 0.020};
  std::vector<double> sync_wall, sync_mpc;
  std::array<std::vector<double>, kLatencies_s.size()> async_wall;
  std::array<bool, kLatencies_s.size()> async_fell{};
  for (int round = 0; round < kTrotRounds; ++round) {
    const TrotRound sync = run_trot(config, robot, false, duration_s);
    sync_wall.push_back(sync.loop_wall_s / sync.sim_s);
    sync_mpc.push_back(sync.summary["wall_s_per_sim_s"]["mpc"].as_number());
    for (std::size_t i = 0; i < kLatencies_s.size(); ++i) {
      const TrotRound async = run_trot(config, robot, true, duration_s,
                                       {"locomotion.mpc.async_latency_s=" + config::number_text(kLatencies_s[i])});
      async_wall[i].push_back(async.loop_wall_s / async.sim_s);
      async_fell[i] = async_fell[i] || async.summary["fell"].as_bool();
    }
  }
  const double sync = percentile(sync_wall, 0.5), mpc = percentile(sync_mpc, 0.5);
  nlohmann::json by_latency = nlohmann::json::array();
  for (std::size_t i = 0; i < kLatencies_s.size(); ++i) {
    const double async = percentile(async_wall[i], 0.5);
    by_latency.push_back({{"async_latency_s", kLatencies_s[i]},
                          {"wall_ms_per_sim_s_async", async * kMsPerS},
                          {"mpc_share_off_the_wall", mpc > 0.0 ? (sync - async) / mpc : 0.0},
                          {"fell", async_fell[i]}});
  }
  return {{"wall_ms_per_sim_s_sync", sync * kMsPerS}, {"wall_ms_per_sim_s_sync_mpc", mpc * kMsPerS},
          {"async", by_latency}};
}

// No core free: as many busy processes as this one may use CPUs, with sync
// and async interleaved over kTrotRounds rounds; CPU time of the loop per
// simulated second (AsyncMpc's kAuto should move the solves to the caller and
// cost what sync does), and where the async solves ran.
nlohmann::json measure_no_core_free(const std::filesystem::path& config, const std::filesystem::path& robot,
                                    double duration_s) {
  std::vector<double> sync_cpu, async_cpu, sync_wall, async_wall;
  double on_caller = 0.0, solves = 0.0;
  const CpuHogs busy;
  for (int round = 0; round < kTrotRounds; ++round) {
    const TrotRound sync = run_trot(config, robot, false, duration_s);
    const TrotRound async = run_trot(config, robot, true, duration_s);
    sync_cpu.push_back(sync.loop_cpu_s / sync.sim_s);
    async_cpu.push_back(async.loop_cpu_s / async.sim_s);
    sync_wall.push_back(sync.loop_wall_s / sync.sim_s);
    async_wall.push_back(async.loop_wall_s / async.sim_s);
    const double caller = async.summary["mpc_async_solves_on_caller"].as_number();
    on_caller += caller;
    solves += caller + async.summary["mpc_async_solves_on_worker"].as_number();
  }
  return {{"busy_processes", busy.count()},
          {"cpu_ms_per_sim_s",
           {{"loop", percentile(sync_cpu, 0.5) * kMsPerS}, {"loop_async", percentile(async_cpu, 0.5) * kMsPerS}}},
          {"wall_ms_per_sim_s",
           {{"loop", percentile(sync_wall, 0.5) * kMsPerS}, {"loop_async", percentile(async_wall, 0.5) * kMsPerS}}},
          {"async_to_sync_cpu_ratio", percentile(async_cpu, 0.5) / percentile(sync_cpu, 0.5)},
          {"async_solves_on_caller_share", solves > 0.0 ? on_caller / solves : 0.0}};
}

}  // namespace

// The async trot's other cases, against sync on the Laikago: one CPU, a core
// free by latency, and no core free (the functions above); and whether a
// second core was free before them (runnable threads on the machine, from
// /proc/stat, against the CPUs this process may use).
static nlohmann::json bench_trot_async_cases(const std::filesystem::path& config, const std::filesystem::path& robot,
                                             double duration_s) {
  const long runnable = runnable_threads();
  const int cpus = mpc::usable_cpus();
  nlohmann::json out = {{"usable_cpus", cpus}, {"runnable_threads_before", runnable},
                        {"second_core_free", cpus >= 2 && runnable >= 0 && runnable < cpus}};
  measure_one_cpu(config, duration_s, out);
  out["core_free_by_latency"] = measure_core_free_by_latency(config, robot, duration_s);  // before the busy processes
  out["no_core_free"] = measure_no_core_free(config, robot, duration_s);
  return out;
}

nlohmann::json bench_trot(double duration_s) {
  const std::filesystem::path data = data_dir();
  const std::filesystem::path config = data / "configs/trot.yaml";
  nlohmann::json out;
  out["benchmark"] = "trot: configs/trot.yaml with its log, no video, no plots; CPU and wall time per simulated second, "
                     "medians of " + std::to_string(kTrotRounds) + " interleaved rounds of sync, async and physics alone";
  out["laikago"] = trot_figures(config, data / "robots/laikago/laikago.yaml", duration_s);
  out["a1"] = trot_figures(config, data / "robots/a1/a1.yaml", duration_s);
  out["cores_online"] = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN));
  out["targets"] = {{"laikago.loop_to_physics_cpu_ratio", "<= 2.0"}, {"a1.loop_to_physics_cpu_ratio", "<= 2.5"}};
  out["loop_to_physics_cpu_ratio"] = out["laikago"]["loop_to_physics_cpu_ratio"];
  out["real_time_factor"] = out["laikago"]["real_time_factor"];
  out["async_cases"] = bench_trot_async_cases(config, data / "robots/laikago/laikago.yaml", duration_s);
  return out;
}

}  // namespace quadsim::app
