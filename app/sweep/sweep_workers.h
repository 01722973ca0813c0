// The processes that run a sweep's points: a supervisor forks workers, each
// of which runs the points it is sent one after another, exactly as `quadsim
// run` would, and writes each point's point.json from how it ended. Used by
// the local pool and by `quadsim sweep point` under Slurm (sweep_run.cc).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/sweep/sweep_options.h"

namespace quadsim::app {

// A point's worker exits with this when it cannot redirect its output or
// outlive its supervisor (before anything runs); its point is recorded "error".
inline constexpr int kExitPointSetup = 71;

// How a point ended, as its point.json records it.
struct PointEnd {
  int index = -1;
  int exit_code = -1;
  double wall_s = 0.0;
  double cpu_s = 0.0;
};

// Supervises running points until all have ended, each in one of its workers
// (forked when needed, at most one point each at a time):
// past timeout_s a point's worker is killed (its process group); on a stop
// signal each busy worker gets SIGTERM (its run stops at the next step and
// writes an interrupted summary) and, past a grace of 10 s, SIGKILL.
class PointSupervisor {
 public:
  // `plan` (plan.json's contents) and `runner` must outlive the supervisor.
  PointSupervisor(const std::filesystem::path& out_dir, const nlohmann::json& plan, const PointRunner& runner);
  // Idle workers end when their socket closes; a busy one (a throw mid-sweep) is killed.
  ~PointSupervisor();
  PointSupervisor(const PointSupervisor&) = delete;
  PointSupervisor& operator=(const PointSupervisor&) = delete;
  // Starts point `index` on an idle worker, forking one if none is idle. Throws OutputError when its directory cannot be made.
  void start(int index);
  // Points started and not yet ended.
  std::size_t running() const;
  // Waits up to `wait` for a point to end; returns those that ended (their point.json written).
  std::vector<PointEnd> poll(std::chrono::milliseconds wait);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim::app
