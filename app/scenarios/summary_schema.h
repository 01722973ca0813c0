// The keys of each scenario kind's summary.json, declared once: what a sweep
// checks its metrics and success criterion against before anything runs, and
// what `sweep aggregate` checks a point's summary against (a key of the wrong
// type is bad input, not a silent empty cell). tests/app/sweep_test.cc runs
// every kind and checks that its summary has exactly these keys and types.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "app/config/run_config.h"
#include "app/outputs/summary.h"

namespace quadsim::app {

// A JSON value's kind; null is allowed for every key (a statistic of no samples, NaN).
enum class SummaryType { kNumber, kBool, kString, kArray };

// A leaf of a summary: a top-level key, or a.b inside a fixed object (video.fps).
// An array leaf's elements are not declared (segments.0.vx_mean_mps is a valid path).
struct SummaryKey {
  std::string_view path;
  SummaryType type;
  std::string_view meaning;  // one line, for docs/reference/summary.md (app/cli/schema_doc.h)
};

// Every key a summary of this kind may have.
std::span<const SummaryKey> summary_keys(ScenarioKind kind);

// Whether a metric or criterion path names something in such a summary: a
// leaf, an object above leaves (wall_s_per_sim_s), or a path into an array leaf.
bool summary_has(ScenarioKind kind, std::string_view path);

// The declared path nearest to a misspelled one (edit distance), "" if none is near.
std::string nearest_summary_key(ScenarioKind kind, std::string_view path);

// "number", "bool", "string", "array".
std::string_view summary_type_name(SummaryType type);

// Whether value (not null) has the type.
bool summary_type_matches(SummaryType type, const Summary& value);

}  // namespace quadsim::app
