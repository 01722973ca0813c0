// A sweep: one base scenario run at many points of a parameter space.
//
// A sweep file (configs/sweeps/*.yaml, docs/guides/sweeps.md) names a base scenario,
// axes (a --set key with a list of values or a numeric range), how the axes
// combine, seeds, the summary keys to tabulate and a success criterion.
// load_sweep() expands it into points and checks every point against the
// scenario's own schema before anything runs: a point is the base scenario
// plus --set assignments, so a sweep can only ask for what `quadsim run
// --set` accepts.
//
// Each point runs in a worker process (forked by the local pool, or by `quadsim
// sweep point OUT INDEX...` in a Slurm array task; app/sweep/sweep_run.cc) into OUT/points/<id>/, where
// id = 4-digit index + '-' + 8 hex digits of the point's resolved config:
// the same point has the same directory whatever the backend or order, and a
// changed point a new one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/schema.h"

namespace quadsim::app {

enum class AxisScale { kLinear, kLog };
inline const config::Names<AxisScale> kAxisScaleNames{{{AxisScale::kLinear, "linear"}, {AxisScale::kLog, "log"}}};

// count values from `from` to `to` (both included), evenly spaced on the scale.
struct AxisRange {
  double from = 0.0;
  double to = 1.0;
  int count = 2;
  AxisScale scale = AxisScale::kLinear;
  template <class V> void visit(V& v) {
    v("from", from, "first value");
    v("to", to, "last value");
    v("count", count, config::between(1, 100000), "number of values, both ends included");
    v("scale", scale, kAxisScaleNames, "spacing of the values: linear or log");
  }
};

// One dimension: a --set key (list indices allowed: locomotion.commands[1].vx_mps)
// and either a list of YAML values or a numeric range.
struct SweepAxis {
  std::string key;
  std::vector<config::YamlText> values;
  std::optional<AxisRange> range;
  template <class V> void visit(V& v) {
    v("key", key, "the --set key the axis varies (list indices allowed)");
    v("values", values, "the axis's values, as YAML (or give range)");
    v("range", range, "a numeric range instead of values");
  }
};

// grid: every combination (first axis slowest); zip: the i-th value of every
// axis together (equal lengths); random / latin_hypercube: `samples` points
// drawn with sample_seed (ranges continuous, log-uniform on a log scale;
// value lists by index; Latin hypercube: one sample per stratum of each axis).
enum class Combine { kGrid, kZip, kRandom, kLatinHypercube };
inline const config::Names<Combine> kCombineNames{
    {{Combine::kGrid, "grid"}, {Combine::kZip, "zip"}, {Combine::kRandom, "random"}, {Combine::kLatinHypercube, "latin_hypercube"}}};

// What an array task asks Slurm for (the command line may override each).
struct SlurmOptions {
  std::string partition;        // "" = the cluster's default partition
  double time_min = 30.0;       // per task
  int mem_mb = 2048;            // per task
  int throttle = 0;             // at most this many tasks at once (%N); 0 = no limit
  int points_per_task = 0;      // points one array task runs, one after another; 0 = chosen (docs/guides/slurm.md)
  int max_queued_tasks = 0;     // the site's per-user queue limit (MaxSubmitJobs); 0 = half of MaxJobCount
  template <class V> void visit(V& v) {
    v("partition", partition, "partition; \"\": the cluster's default");
    v("time_min", time_min, config::between(1.0, 10080.0), "time limit per array task");
    v("mem_mb", mem_mb, config::between(64, 1048576), "memory per array task");
    v("throttle", throttle, config::between(0, 100000), "at most this many tasks at once (%N); 0: no limit");
    v("points_per_task", points_per_task, config::between(0, 100000), "points one array task runs in turn; 0: chosen (docs/guides/slurm.md)");
    v("max_queued_tasks", max_queued_tasks, config::between(0, 100000000), "the site's per-user queue limit; 0: half of MaxJobCount");
  }
};

struct SweepPlots {
  std::string metric;  // heat map and line plots: this summary key (default: the first of metrics)
  template <class V> void visit(V& v) { v("metric", metric, "the summary key of the heat map and line plots (default: the first metric)"); }
};

// A plan of more points than this is refused before it is expanded (a typo's
// grid of 10^9 points would fill memory); max_points: or --max-points raise it.
inline constexpr int kDefaultMaxPoints = 100000;
// The most a sweep file or --max-points may allow (every point is checked as a scenario up front).
inline constexpr int kMaxMaxPoints = 100000000;

// The sweep file, as written.
struct SweepFile {
  config::FilePath base;                // the scenario, relative to the sweep file
  std::vector<std::string> set;         // fixed --set assignments for every point
  std::vector<SweepAxis> axes;
  Combine combine = Combine::kGrid;
  int samples = 0;                      // random / latin_hypercube
  unsigned sample_seed = 0;
  config::YamlText seeds;               // a count n (seeds 0..n-1) or a list; unset: the base's seed
  std::vector<std::string> metrics;     // summary keys for sweep.csv and the plots
  std::string success;                  // criterion (app/sweep/sweep_expr.h); "" = the run exited 0
  double timeout_s = 600.0;             // per point, wall clock
  int max_points = kDefaultMaxPoints;   // a larger plan is refused before it is expanded
  bool report = false;                  // each point's report.html (else `quadsim report OUT/points/<id>` on demand)
  SlurmOptions slurm;
  SweepPlots plots;
  template <class V> void visit(V& v) {
    v("base", base, "the base scenario (relative to the sweep file)");
    v("set", set, "fixed --set assignments for every point");
    v("axes", axes, "the dimensions of the study");
    v("combine", combine, kCombineNames, "grid: every combination; zip: i-th values together; random, latin_hypercube: samples points");
    v("samples", samples, config::between(0, 1000000), "random, latin_hypercube: number of points drawn");
    v("sample_seed", sample_seed, "random, latin_hypercube: seed of the draw");
    v("seeds", seeds, "a count n (seeds 0..n-1) or a list of seeds per point; unset: the base's seed");
    v("metrics", metrics, "summary keys for sweep.csv and the plots");
    v("success", success, "success criterion (app/sweep/sweep_expr.h); \"\": the run exited 0");
    v("timeout_s", timeout_s, config::between(1.0, 1e6), "wall-clock limit per point");
    v("max_points", max_points, config::between(1, kMaxMaxPoints), "a larger plan is refused before it is expanded");
    v("report", report, "write each point's report.html");
    v("slurm", slurm, "what an array task asks Slurm for (--backend slurm)");
    v("plots", plots, "the sweep's plots");
  }
};

struct SweepPoint {
  int index = 0;
  std::vector<std::string> values;     // one per axis, as YAML text
  unsigned seed = 0;
  std::vector<std::string> overrides;  // set, then the axes, then seed=: what `quadsim run --set` gets
  std::string hash;                    // 8 hex digits of the resolved config (FNV-1a 64, folded)
  double duration_s = 0.0;             // simulated; for the Slurm backend's estimate of a point's wall time
  std::string id() const;              // "0007-1a2b3c4d"
};

struct SweepPlan {
  std::filesystem::path file;         // the sweep file, absolute
  SweepFile spec;
  std::vector<std::string> axis_keys;
  std::vector<SweepPoint> points;
};

// Reads and expands a sweep file; every point is loaded as a scenario (its
// keys and ranges checked, its robot and URDF loaded once per robot, its
// outputs inside its own folder) and the metrics and success criterion are
// checked against the scenario's summary keys (app/scenarios/summary_schema.h) before
// this returns. A plan larger than max_points (the file's, or the override)
// is refused from the axes' sizes, before anything is expanded. Throws
// InputError naming the sweep file and the axis, value or key at fault.
SweepPlan load_sweep(const std::filesystem::path& file, std::optional<int> max_points = std::nullopt);

// 64-bit FNV-1a: a stable hash for point identities (std::hash is not stable
// across library versions).
std::uint64_t fnv1a64(const std::string& text);

}  // namespace quadsim::app
