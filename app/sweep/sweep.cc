#include "app/sweep/sweep.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <tuple>

#include "app/config/config_io.h"
#include "app/config/run_config.h"
#include "app/scenarios/scenario.h"
#include "app/scenarios/summary_schema.h"
#include "app/sweep/sweep_expr.h"
#include "core/input_error.h"

namespace quadsim::app {
namespace {

// Shortest text that reads back as the same double ("0.2", not "0.20000000000000001").
std::string number_text(double x) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return ec == std::errc() ? std::string(buffer, end) : std::to_string(x);
}

// A grid value as a person would write it: 15 significant digits drop the
// last-bit noise of from + i * step (0.6, not 0.6000000000000001).
std::string grid_text(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.15g", x);
  return number_text(std::strtod(buffer, nullptr));
}

// A uniform double in [0, 1) from the engine's raw 64 bits: the standard fixes
// mt19937_64's sequence but not uniform_real_distribution's, and a sweep's
// samples must be the same on every machine.
double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// A uniform integer in [0, n) (n > 0), by rejection so it is unbiased and portable.
std::size_t below(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  for (;;) {
    const std::uint64_t r = rng();
    if (r < limit) return static_cast<std::size_t>(r % n);
  }
}

// The range's value at s in [0, 1]: from + s (to - from), on its scale.
double range_value(const AxisRange& r, double s) {
  if (r.scale == AxisScale::kLog) return std::exp(std::log(r.from) + s * (std::log(r.to) - std::log(r.from)));
  return r.from + s * (r.to - r.from);
}

// One axis ready to sample: its values (list axes, or a range expanded on a
// grid) and, for a range, how to draw a continuous value at u in [0, 1).
struct Axis {
  std::string key;
  std::vector<std::string> values;
  std::optional<AxisRange> range;
  std::string at(double u) const {
    if (!range) return values[std::min(values.size() - 1, static_cast<std::size_t>(u * values.size()))];
    return number_text(range_value(*range, u));
  }
};

Axis expand_axis(const SweepAxis& a, const std::string& file, const std::string& where) {
  if (a.key.empty()) throw input_error(file, where + ".key", "missing; expected a --set key such as locomotion.commands[1].vx_mps");
  Axis axis{a.key, {}, a.range};
  if (a.range && !a.values.empty())
    throw input_error(file, where, "has both values and range; expected one of them");
  if (a.range) {
    const AxisRange& r = *a.range;
    if (!std::isfinite(r.from) || !std::isfinite(r.to))
      throw input_error(file, where + ".range", "from/to must be finite numbers");
    if (r.scale == AxisScale::kLog && (r.from <= 0.0 || r.to <= 0.0))
      throw input_error(file, where + ".range", "from " + number_text(r.from) + ", to " + number_text(r.to) +
                                                    ": a log scale needs both > 0");
    for (int i = 0; i < r.count; ++i) {
      const double s = r.count == 1 ? 0.0 : static_cast<double>(i) / (r.count - 1);
      axis.values.push_back(grid_text(range_value(r, s)));
    }
    // The end points exactly as written, not as the formula rounds them.
    axis.values.front() = number_text(r.from);
    if (r.count > 1) axis.values.back() = number_text(r.to);
  } else {
    for (const auto& v : a.values) axis.values.push_back(v.text);
  }
  if (axis.values.empty()) throw input_error(file, where, "no values; expected a non-empty values list or a range");
  return axis;
}

// Index tuples into the axes' value lists, or values drawn directly (random / LHS).
std::vector<std::vector<std::string>> combine(const std::vector<Axis>& axes, const SweepFile& spec, const std::string& file) {
  std::vector<std::vector<std::string>> points;
  const bool sampled = spec.combine == Combine::kRandom || spec.combine == Combine::kLatinHypercube;
  if (sampled && spec.samples <= 0)
    throw input_error(file, "samples", "value " + std::to_string(spec.samples) + ", expected > 0 for combine: " +
                                           kCombineNames(spec.combine));
  if (!sampled && spec.samples != 0)
    throw input_error(file, "samples", "is only for combine: random or latin_hypercube (combine is " +
                                           std::string(kCombineNames(spec.combine)) + ")");
  if (axes.empty()) return {{}};
  switch (spec.combine) {
    case Combine::kGrid: {
      std::vector<std::size_t> i(axes.size(), 0);
      for (;;) {
        std::vector<std::string> p;
        for (std::size_t a = 0; a < axes.size(); ++a) p.push_back(axes[a].values[i[a]]);
        points.push_back(std::move(p));
        std::size_t a = axes.size();
        while (a > 0 && ++i[a - 1] == axes[a - 1].values.size()) i[--a] = 0;
        if (a == 0) break;
      }
      break;
    }
    case Combine::kZip: {
      for (std::size_t a = 1; a < axes.size(); ++a)
        if (axes[a].values.size() != axes[0].values.size())
          throw input_error(file, "axes[" + std::to_string(a) + "]",
                            std::to_string(axes[a].values.size()) + " values, axes[0] has " +
                                std::to_string(axes[0].values.size()) + "; combine: zip needs equal lengths");
      for (std::size_t k = 0; k < axes[0].values.size(); ++k) {
        std::vector<std::string> p;
        for (const auto& axis : axes) p.push_back(axis.values[k]);
        points.push_back(std::move(p));
      }
      break;
    }
    case Combine::kRandom:
    case Combine::kLatinHypercube: {
      std::mt19937_64 rng(spec.sample_seed);
      const std::size_t n = static_cast<std::size_t>(spec.samples);
      // strata[a][k]: the stratum of axis a for sample k (a random permutation for LHS).
      std::vector<std::vector<std::size_t>> strata(axes.size());
      for (auto& s : strata) {
        for (std::size_t k = 0; k < n; ++k) s.push_back(k);
        if (spec.combine == Combine::kLatinHypercube)
          for (std::size_t k = n; k > 1; --k) std::swap(s[k - 1], s[below(rng, k)]);
      }
      for (std::size_t k = 0; k < n; ++k) {
        std::vector<std::string> p;
        for (std::size_t a = 0; a < axes.size(); ++a) {
          const double u = spec.combine == Combine::kLatinHypercube ? (strata[a][k] + unit(rng)) / n : unit(rng);
          p.push_back(axes[a].at(u));
        }
        points.push_back(std::move(p));
      }
      break;
    }
  }
  return points;
}

std::vector<unsigned> seeds_of(const SweepFile& spec, const RunConfig& base, const std::string& file) {
  if (spec.seeds.text.empty()) return {base.seed};
  const YAML::Node n = YAML::Load(spec.seeds.text);
  auto as_seed = [&](const YAML::Node& item) -> unsigned {
    const std::string text = item.IsScalar() ? item.Scalar() : config::flow_text(item);
    unsigned long long value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (!item.IsScalar() || ec != std::errc() || end != text.data() + text.size() || value > UINT32_MAX)
      throw input_error(file, "seeds", "value " + text + ", expected an integer seed in [0, 4294967295]");
    return static_cast<unsigned>(value);
  };
  std::vector<unsigned> seeds;
  if (n.IsSequence()) {
    for (const auto& item : n) seeds.push_back(as_seed(item));
    if (seeds.empty()) throw input_error(file, "seeds", "an empty list; expected seeds or a count");
    std::set<unsigned> unique(seeds.begin(), seeds.end());
    if (unique.size() != seeds.size()) throw input_error(file, "seeds", "a seed is listed twice");
    return seeds;
  }
  const unsigned count = as_seed(n);
  if (count == 0 || count > 100000)
    throw input_error(file, "seeds", "count " + std::to_string(count) + ", expected 1 to 100000 (or a list of seeds)");
  for (unsigned s = 0; s < count; ++s) seeds.push_back(s);
  return seeds;
}

std::string hex8(std::uint64_t h) {
  char buffer[9];
  std::snprintf(buffer, sizeof buffer, "%08x", static_cast<unsigned>((h >> 32) ^ (h & 0xffffffffu)));
  return buffer;
}

// A plan's size from its axes, before it is expanded: the product of the axis
// lengths (grid), one axis's length (zip) or samples, times the seeds;
// refused past the limit with the size and how to raise it.
void check_plan_size(const std::vector<Axis>& axes, const SweepFile& spec, std::size_t seeds, int limit, bool from_command_line,
                     const std::string& file) {
  const auto max = static_cast<std::uint64_t>(limit);
  // Saturates one past the limit: a product of many axes must not overflow.
  auto times = [max](std::uint64_t a, std::uint64_t b) { return b != 0 && a > max / b ? max + 1 : a * b; };
  std::uint64_t combinations = 1;
  std::string factors;
  if (spec.combine == Combine::kRandom || spec.combine == Combine::kLatinHypercube) {
    combinations = static_cast<std::uint64_t>(std::max(spec.samples, 0));
    factors = std::to_string(spec.samples) + " samples";
  } else if (spec.combine == Combine::kZip) {
    combinations = axes.empty() ? 1 : axes[0].values.size();
    factors = std::to_string(combinations) + " zipped values";
  } else {
    for (const Axis& axis : axes) {
      combinations = times(combinations, axis.values.size());
      factors += (factors.empty() ? "" : " x ") + std::to_string(axis.values.size());
    }
    if (factors.empty()) factors = "1";
  }
  const std::uint64_t points = times(combinations, seeds);
  if (points <= max) return;
  // The exact size for the message, in floating point when it would overflow.
  long double exact = spec.combine == Combine::kGrid ? 1.0L : static_cast<long double>(combinations);
  if (spec.combine == Combine::kGrid)
    for (const Axis& axis : axes) exact *= static_cast<long double>(axis.values.size());
  exact *= static_cast<long double>(seeds);
  char size[64];
  if (exact < 1e18L) std::snprintf(size, sizeof size, "%.0Lf", exact);
  else std::snprintf(size, sizeof size, "%.3Le", exact);
  throw input_error(file, from_command_line ? "--max-points" : "max_points",
                    std::string("the plan has ") + size + " points (" + factors + " x " + std::to_string(seeds) +
                        (seeds == 1 ? " seed" : " seeds") + "), more than the limit of " + std::to_string(limit) +
                        "; refused before expanding it (raise max_points: in the sweep file or --max-points, up to " +
                        std::to_string(kMaxMaxPoints) + ")");
}

// A point writes only inside its own folder: an absolute video.file would be
// the same file for every point, and ../ would leave the folder (and the sweep).
void check_point_outputs(const RunConfig& config) {
  const std::tuple<const char*, const std::string*, bool> outputs[] = {
      {"video.file", &config.video.file, config.video.enabled},
      {"video.frames_dir", &config.video.frames_dir, !config.video.frames_dir.empty()}};
  for (const auto& [key, value, written] : outputs) {
    if (!written) continue;
    const std::filesystem::path p = std::filesystem::path(*value).lexically_normal();
    if (p.is_absolute())
      throw InputError(std::string(key) + ": value '" + *value +
                       "' is an absolute path: every point would write the same file; expected a path inside the point's folder");
    if (!p.empty() && *p.begin() == "..")
      throw InputError(std::string(key) + ": value '" + *value + "' leaves the point's folder; expected a path inside it");
  }
}

}  // namespace

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string SweepPoint::id() const {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%04d", index);
  return std::string(buffer) + "-" + hash;
}

SweepPlan load_sweep(const std::filesystem::path& path, std::optional<int> max_points) {
  SweepPlan plan;
  plan.file = std::filesystem::absolute(path).lexically_normal();
  const std::string file = path.string();
  const YAML::Node root = config::load_yaml(path);
  config::ConfigReader::read_file(path, plan.spec, root);
  const SweepFile& spec = plan.spec;
  if (spec.base.path.empty()) throw input_error(file, "base", "missing; expected the base scenario's path");

  // The fixed assignments against the base: a bad one is reported where the sweep file wrote it.
  RunConfig base_config;
  try {
    base_config = load_run_config(spec.base.path, spec.set);
    check_point_outputs(base_config);
  } catch (const InputError& e) {
    throw input_error(file, "base / set", e.what());
  }
  std::vector<Axis> axes;
  std::set<std::string> keys;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const std::string where = "axes[" + std::to_string(a) + "]";
    Axis axis = expand_axis(spec.axes[a], file, where);
    if (!keys.insert(axis.key).second) throw input_error(file, where + ".key", "'" + axis.key + "' is swept twice");
    if (axis.key == "seed") throw input_error(file, where + ".key", "'seed' is not an axis; use seeds:");
    plan.axis_keys.push_back(axis.key);
    axes.push_back(std::move(axis));
  }
  if (spec.axes.empty() && spec.seeds.text.empty())
    throw input_error(file, "axes", "missing; expected at least one axis (or seeds:)");
  const std::vector<unsigned> seeds = seeds_of(spec, base_config, file);
  check_plan_size(axes, spec, seeds.size(), max_points.value_or(spec.max_points), max_points.has_value(), file);

  // Each axis value alone, against the base.
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const Axis& axis = axes[a];
    const std::string where = "axes[" + std::to_string(a) + "]";
    for (const std::string& value : axis.values) {
      std::vector<std::string> overrides = spec.set;
      overrides.push_back(axis.key + "=" + value);
      try {
        check_point_outputs(load_run_config(spec.base.path, overrides));
      } catch (const InputError& e) {
        throw input_error(file, where + " (" + axis.key + ") value " + value, e.what());
      }
    }
  }
  for (const auto& key : spec.metrics)
    if (key.empty()) throw input_error(file, "metrics", "an empty key");
  std::vector<std::string> criterion_keys;
  if (!spec.success.empty()) {
    try {
      criterion_keys = Criterion::parse(spec.success).identifiers();
    } catch (const CriterionError& e) {
      throw input_error(file, "success", "'" + spec.success + "': " + e.what());
    }
  }
  // What the table reads from each point's summary, against the summary's schema.
  std::set<ScenarioKind> kinds_checked;
  auto check_summary_keys = [&](ScenarioKind kind) {
    if (!kinds_checked.insert(kind).second) return;
    auto check = [&](const std::string& key, const std::string& where, const std::string& prefix) {
      if (summary_has(kind, key)) return;
      const std::string near = nearest_summary_key(kind, key);
      throw input_error(file, where, prefix + "'" + key + "' is not a key of a " + kScenarioNames(kind) +
                                         " summary" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                                         " (docs/guides/sweeps.md, Metrics)");
    };
    for (const auto& key : spec.metrics) check(key, "metrics", "");
    if (!spec.plots.metric.empty()) check(spec.plots.metric, "plots.metric", "");
    for (const auto& key : criterion_keys) check(key, "success", "'" + spec.success + "': key ");
  };
  check_summary_keys(base_config.scenario);

  // Every point whole: cross-field rules see the combination.
  std::set<std::filesystem::path> robots_checked;
  for (const auto& values : combine(axes, spec, file)) {
    for (const unsigned seed : seeds) {
      SweepPoint p;
      p.index = static_cast<int>(plan.points.size());
      p.values = values;
      p.seed = seed;
      p.overrides = spec.set;
      for (std::size_t a = 0; a < axes.size(); ++a) p.overrides.push_back(axes[a].key + "=" + values[a]);
      p.overrides.push_back("seed=" + std::to_string(seed));
      RunConfig config;
      try {
        config = load_run_config(spec.base.path, p.overrides);
        check_point_outputs(config);
        // The robot and URDF are loaded once per robot file (loading is the slow part).
        if (robots_checked.insert(config.robot.path).second) prepare(config, spec.base.path);
      } catch (const InputError& e) {
        throw input_error(file, "point " + std::to_string(p.index), e.what());
      }
      check_summary_keys(config.scenario);
      p.hash = hex8(fnv1a64(config::to_yaml(config)));
      p.duration_s = config.duration_s;
      plan.points.push_back(std::move(p));
    }
  }
  return plan;
}

}  // namespace quadsim::app
