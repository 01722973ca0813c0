// `quadsim bench soak`: memory over a long trot (issue 13, item 8).
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "app/bench/bench.h"
#include "app/config/data_dir.h"
#include "app/run/run.h"
#include "app/config/run_config.h"
#include "app/simulation/simulation_impl.h"

namespace quadsim::app {
namespace {

// How often the sampler reads the resident set: often enough for a slope over minutes.
constexpr std::chrono::milliseconds kSamplePeriod{250};
// The growth is fitted after this share of the run's wall time: set-up, the first
// MPC patterns and the allocator's arenas have settled by then.
constexpr double kFitFromFraction = 0.2;
constexpr double kBytesPerMiB = 1024.0 * 1024.0;
constexpr double kSecondsPerHour = 3600.0;

// Resident set now, bytes (/proc/self/statm's second field, in pages).
double rss_bytes() {
  long pages_total = 0, pages_resident = 0;
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (f == nullptr) return 0.0;
  if (std::fscanf(f, "%ld %ld", &pages_total, &pages_resident) != 2) pages_resident = 0;
  std::fclose(f);
  return static_cast<double>(pages_resident) * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

// The process's resident high-water mark so far, bytes (getrusage: KiB).
double peak_rss_bytes() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

struct Sample {
  double wall_s;
  double rss_bytes;
};

// Samples the resident set on a thread of its own while a run goes on.
class RssSampler {
 public:
  RssSampler() : start_(std::chrono::steady_clock::now()), thread_([this] { loop(); }) {}
  ~RssSampler() { stop(); }
  std::vector<Sample> stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    return samples_;
  }

 private:
  void loop() {
    while (!stop_) {
      samples_.push_back({std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(), rss_bytes()});
      std::this_thread::sleep_for(kSamplePeriod);
    }
  }
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> stop_{false};
  std::vector<Sample> samples_;
  std::thread thread_;
};

// Least-squares slope of RSS against wall time over the samples after `from_s`, bytes per wall second.
double slope_bytes_per_s(const std::vector<Sample>& samples, double from_s) {
  double n = 0, st = 0, sr = 0, stt = 0, str = 0;
  for (const Sample& s : samples) {
    if (s.wall_s < from_s) continue;
    n += 1;
    st += s.wall_s;
    sr += s.rss_bytes;
    stt += s.wall_s * s.wall_s;
    str += s.wall_s * s.rss_bytes;
  }
  const double denominator = n * stt - st * st;
  return n >= 2 && denominator > 0 ? (n * str - st * sr) / denominator : 0.0;
}

nlohmann::json soak_case(const std::string& name, double duration_s, const std::vector<std::string>& overrides) {
  const std::filesystem::path config = data_dir() / "configs/trot.yaml";
  RunOptions o;
  o.config_path = config;
  o.out_dir = std::filesystem::temp_directory_path() / ("quadsim_bench_soak_" + name);
  o.progress = false;
  std::vector<std::string> all = {"duration_s=" + std::to_string(duration_s), "log.rate_hz=1", "locomotion.plots=false"};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const RunConfig c = load_run_config(config, all);
  const double rss_start = rss_bytes();
  const auto t0 = std::chrono::steady_clock::now();
  RssSampler sampler;
  const RunResult r = run_scenario(c, o);
  const std::vector<Sample> samples = sampler.stop();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double rss_end = rss_bytes();
  double rss_peak = rss_start;
  for (const Sample& s : samples) rss_peak = std::max(rss_peak, s.rss_bytes);
  // Two points past the set-up (robot, world, renderer, the first MPC patterns): the
  // first sample after kFitFromFraction of the wall time and the last one in the run.
  const Sample* warm = nullptr;
  for (const Sample& s : samples)
    if (warm == nullptr && s.wall_s >= kFitFromFraction * wall_s) warm = &s;
  const double warm_rss = warm ? warm->rss_bytes : rss_start;
  const double last_rss = samples.empty() ? rss_end : samples.back().rss_bytes;
  const double sim_s = r.summary["sim_time_s"].get<double>();
  // Wall time runs in step with simulated time in a steady trot, so a slope per wall
  // second is one per simulated second scaled by the real-time factor.
  const double fitted_per_sim_s = slope_bytes_per_s(samples, kFitFromFraction * wall_s) * wall_s / sim_s;
  nlohmann::json out = {
      {"sim_time_s", sim_s},
      {"wall_s", wall_s},
      {"real_time_factor", r.summary["real_time_factor"]},
      {"fell", r.fell},
      {"diverged", r.diverged},
      {"final_position_m", r.summary["final_position_m"]},
      {"mpc_solves", r.summary["mpc_solves"]},
      {"rss_start_MiB", rss_start / kBytesPerMiB},
      {"rss_end_MiB", rss_end / kBytesPerMiB},
      {"rss_peak_MiB", rss_peak / kBytesPerMiB},
      {"rss_samples", samples.size()},
      {"rss_after_warmup_MiB", warm_rss / kBytesPerMiB},
      {"growth_end_minus_start_MiB_per_sim_hour", (rss_end - rss_start) / kBytesPerMiB * kSecondsPerHour / sim_s},
      {"growth_after_warmup_MiB_per_sim_hour",
       (last_rss - warm_rss) / kBytesPerMiB * kSecondsPerHour / ((1.0 - kFitFromFraction) * sim_s)},
      {"growth_fitted_MiB_per_sim_hour", fitted_per_sim_s * kSecondsPerHour / kBytesPerMiB},
  };
  if (c.video.enabled) out["video"] = r.summary["video"];
  std::filesystem::remove_all(o.out_dir);
  return out;
}

}  // namespace

nlohmann::json bench_soak(double duration_s, double video_duration_s) {
  nlohmann::json out;
  out["benchmark"] = "soak: configs/trot.yaml at 0.5 m/s, log at 1 Hz, no plots; resident set (/proc/self/statm) "
                     "before and after the run (set-up included), peak of 4 samples a second; growth past the set-up: after the first "
                     "20 % of the wall time, from two samples and fitted (least squares), scaled to a simulated hour";
  out["no_video"] = soak_case("no_video", duration_s, {"video.enabled=false"});
  if (video_duration_s > 0.0)
    out["video_160x120"] = soak_case("video", video_duration_s,
                                     {"video.enabled=true", "video.width=160", "video.height=120", "video.shadows=false"});
  out["process_peak_rss_MiB"] = peak_rss_bytes() / kBytesPerMiB;
  return out;
}

}  // namespace quadsim::app
