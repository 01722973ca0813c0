// The run report: report.html and the data files its replay loads.
#include "app/report/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "app/outputs/output_file.h"
#include "app/report/report_assets.h"
#include "app/report/report_data.h"
#include "core/input_error.h"

namespace quadsim::app {

namespace {

namespace fs = std::filesystem;
using report::Event;
using report::Log;
using report::number;
using report::read_file;
using report::Timeline;

// What a key of summary.json must hold for the page to read it.
enum class Expect { kBool, kNumber, kNumberOrNull, kInteger, kString, kStringOrNull, kObject, kObjectOrNull, kArray };

bool holds(const nlohmann::json& v, Expect e) {
  switch (e) {
    case Expect::kBool: return v.is_boolean();
    case Expect::kNumber: return v.is_number();
    case Expect::kNumberOrNull: return v.is_number() || v.is_null();
    case Expect::kInteger: return v.is_number_integer();
    case Expect::kString: return v.is_string();
    case Expect::kStringOrNull: return v.is_string() || v.is_null();
    case Expect::kObject: return v.is_object();
    case Expect::kObjectOrNull: return v.is_object() || v.is_null();
    case Expect::kArray: return v.is_array();
  }
  return false;
}

const char* expected_text(Expect e) {
  switch (e) {
    case Expect::kBool: return "true or false";
    case Expect::kNumber: return "a number";
    case Expect::kNumberOrNull: return "a number or null";
    case Expect::kInteger: return "an integer";
    case Expect::kString: return "a string";
    case Expect::kStringOrNull: return "a string or null";
    case Expect::kObject: return "an object";
    case Expect::kObjectOrNull: return "an object or null";
    case Expect::kArray: return "an array";
  }
  return "";
}

// A bad value as the message quotes it: its JSON, cut short when long.
std::string quoted(const nlohmann::json& v) {
  constexpr std::size_t kMaxQuoted = 60;
  const std::string text = v.dump();
  return text.size() <= kMaxQuoted ? text : text.substr(0, kMaxQuoted) + "...";
}

// key, when obj has it, holds what e says; where names obj in the message ("" at the top).
void expect_key(const std::string& file, const nlohmann::json& obj, const std::string& where, const char* key, Expect e) {
  const auto it = obj.find(key);
  if (it == obj.end() || holds(*it, e)) return;
  throw input_error(file, where + key, "value " + quoted(*it) + ": expected " + expected_text(e));
}

// Every key of summary.json the page and its timeline read, checked before anything is written:
// a summary edited by hand or by another tool is bad input named here, never an exception deep in the page.
void check_summary(const fs::path& path, const Summary& s) {
  const std::string file = path.string();
  if (!s.is_object()) throw input_error(file, "top level", "value " + quoted(s) + ": expected an object (a run's summary)");
  for (const char* k : {"fell", "diverged", "interrupted"}) expect_key(file, s, "", k, Expect::kBool);
  for (const char* k : {"fell_at_s", "diverged_at_s", "interrupted_at_s"}) expect_key(file, s, "", k, Expect::kNumberOrNull);
  for (const char* k : {"config_path", "git_revision", "diverged_where"}) expect_key(file, s, "", k, Expect::kString);
  expect_key(file, s, "", "signal", Expect::kStringOrNull);
  expect_key(file, s, "", "segment_settle_s", Expect::kNumber);
  for (const char* k : {"early_contacts", "lost_contacts"}) expect_key(file, s, "", k, Expect::kInteger);
  expect_key(file, s, "", "video", Expect::kObjectOrNull);
  if (s.contains("video") && s["video"].is_object()) expect_key(file, s["video"], "video.", "file", Expect::kStringOrNull);
  for (const char* list : {"segments", "gait_changes"}) {
    expect_key(file, s, "", list, Expect::kArray);
    if (!s.contains(list)) continue;
    for (std::size_t i = 0; i < s[list].size(); ++i) {
      const std::string where = std::string(list) + "[" + std::to_string(i) + "]";
      const nlohmann::json& item = s[list][i];
      if (!item.is_object()) throw input_error(file, where, "value " + quoted(item) + ": expected an object");
      if (std::string(list) == "segments") {
        expect_key(file, item, where + ".", "command", Expect::kObject);
      } else {
        expect_key(file, item, where + ".", "gait", Expect::kString);
        expect_key(file, item, where + ".", "requested_at_s", Expect::kNumber);
        expect_key(file, item, where + ".", "in_effect_from_s", Expect::kNumberOrNull);
      }
    }
  }
}

std::string json_cell(const nlohmann::json& v) {
  if (v.is_string()) return html_escape(v.get<std::string>());
  if (v.is_number_float()) return html_escape(number(v.get<double>()));
  return html_escape(v.dump());
}

// One summary value as a cell; nested objects (video, wall_s_per_sim_s) and arrays of objects as small tables.
std::string value_cell(const std::string& key, const nlohmann::json& value) {
  std::string out;
  if (key == "segments" && value.is_array()) {
    out += "<a href=\"#segments\">" + std::to_string(value.size()) + " command segments: see the per-segment table</a>";
  } else if (value.is_object()) {
    out += "<table class=\"nested\">";
    for (const auto& [k, v] : value.items()) out += "<tr><th>" + html_escape(k) + "</th><td>" + json_cell(v) + "</td></tr>";
    out += "</table>";
  } else if (value.is_array() && !value.empty() &&
             std::all_of(value.begin(), value.end(), [](const nlohmann::json& v) { return v.is_object(); })) {
    // Per-segment figures: one row per segment, one column per key of the first.
    out += "<table class=\"nested\"><tr>";
    for (const auto& [k, v] : value.front().items()) out += "<th>" + html_escape(k) + "</th>";
    out += "</tr>";
    for (const nlohmann::json& row : value) {
      out += "<tr>";
      for (const auto& [k, v] : value.front().items()) out += "<td>" + json_cell(row.value(k, nlohmann::json())) + "</td>";
      out += "</tr>";
    }
    out += "</table>";
  } else {
    out += json_cell(value);
  }
  return out;
}

// The summary's keys by topic, in the order a reader looks (docs/guides/report.md): a key goes to the
// first group that names it or one of its prefixes; one no group names goes to "Other", so none is lost.
struct SummaryGroup {
  const char* id;
  const char* title;
  std::vector<std::string_view> keys;      // exact keys
  std::vector<std::string_view> prefixes;  // keys starting so
};

const std::vector<SummaryGroup>& summary_groups() {
  static const std::vector<SummaryGroup> groups = {
      {"outcome", "Outcome",
       {"fell", "fell_at_s", "diverged", "diverged_at_s", "diverged_where", "interrupted", "signal", "interrupted_at_s"}, {}},
      {"tracking", "Tracking",
       {"evaluation_from_s", "statistics_from_s", "segment_settle_s", "segments", "final_position_m", "joint_error_max_rad"},
       {"vx_", "yaw_", "foot_error_"}},
      {"body", "Body", {"height_ref_mean_m", "max_tilt_rad", "max_foot_slide_m"}, {"base_height_"}},
      {"contacts", "Contacts and gait",
       {"early_contacts", "lost_contacts", "touchdowns", "late_touchdowns", "swing_targets_out_of_reach", "gait_changes",
        "ground_friction"},
       {"touchdown_error_"}},
      {"mpc", "MPC", {}, {"mpc_"}},
      {"estimation", "State estimation", {"state_source"}, {"estimator"}},
      {"actuation", "Actuators, torques and faults", {"actuators", "faults", "torque_max_nm", "saturated_steps", "near_singular_steps"},
       {}},
      {"timing", "Timing", {"sim_time_s", "wall_time_s", "cpu_time_s", "real_time_factor", "steps", "wall_s_per_sim_s", "report_wall_s"},
       {}},
      {"video", "Video", {"video"}, {}},
      {"run", "The run: scenario, robot, controller, provenance",
       {"scenario", "seed", "config_path", "git_revision", "slurm", "robot_path", "urdf_path", "terrain", "controller", "law",
        "plant", "inertia", "controller_dynamics", "plots_error", "figure_error"},
       {}},
  };
  return groups;
}

// The id of the group a key belongs to; "other" when none names it.
const char* group_of(const std::string& key) {
  for (const SummaryGroup& g : summary_groups()) {
    if (std::find(g.keys.begin(), g.keys.end(), key) != g.keys.end()) return g.id;
    for (std::string_view p : g.prefixes)
      if (key.starts_with(p)) return g.id;
  }
  return "other";
}

// The whole summary, grouped by topic; each row carries its key (data-key) for the tests.
std::string summary_sections(const Summary& summary) {
  std::vector<std::pair<const char*, const char*>> order;
  for (const SummaryGroup& g : summary_groups()) order.emplace_back(g.id, g.title);
  order.emplace_back("other", "Other");
  std::string out = "<div id=\"summary\">\n";
  for (const auto& [id, title] : order) {
    std::string rows;
    for (const auto& [key, value] : summary.items())
      if (std::string_view(group_of(key)) == id)
        rows += "<tr data-key=\"" + html_escape(key) + "\"><th>" + html_escape(key) + "</th><td>" + value_cell(key, value) +
                "</td></tr>\n";
    if (rows.empty()) continue;
    out += std::string("<section class=\"summary-group\" id=\"summary-") + id + "\"><h3>" + title +
           "</h3>\n<table class=\"summary\">\n" + rows + "</table></section>\n";
  }
  return out + "</div>\n";
}

// A figure of the verdict or key-figures table: 4 significant digits (summary.json keeps every digit), "?" when null.
std::string figure(const Summary& s, const char* key) {
  const nlohmann::json v = s.value(key, nlohmann::json());
  if (!v.is_number()) return "?";
  if (v.is_number_integer()) return v.dump();  // counts whole, however large
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
  return buf;
}

// The sentence the page opens with: walked, stood or fell, and why; and whether it reads as good news.
std::pair<std::string, bool> verdict(const RunConfig& config, const Summary& s) {
  constexpr double kMmPerM = 1e3;
  if (s.value("diverged", false))
    return {"The simulation diverged at t = " + figure(s, "diverged_at_s") + " s: " + s.value("diverged_where", std::string()) +
                " (a non-finite or exploding state; the run stopped there).",
            false};
  if (s.value("interrupted", false)) {
    const nlohmann::json signal = s.value("signal", nlohmann::json());
    return {"Interrupted by " + (signal.is_string() ? signal.get<std::string>() : std::string("interrupt()")) + " at t = " +
                figure(s, "interrupted_at_s") + " s; everything up to then is written.",
            false};
  }
  if (s.value("fell", false)) {
    const EvaluationConfig& e = config.evaluation;
    const nlohmann::json tilt = s.value("max_tilt_rad", nlohmann::json());
    // With stop_on_fall the run ends at the fall, so a tilt past the bound is what made it fall.
    const bool tilted = e.stop_on_fall && tilt.is_number() && tilt.get<double>() > e.max_tilt_rad;
    const std::string why = tilted ? "the base tilted " + figure(s, "max_tilt_rad") + " rad, past evaluation.max_tilt_rad " +
                                         number(e.max_tilt_rad) + " rad"
                            : e.stop_on_fall ? "the base came lower than evaluation.min_base_height_m " +
                                                   number(e.min_base_height_m) + " m above the ground"
                                             : "the base came lower than evaluation.min_base_height_m " +
                                                   number(e.min_base_height_m) + " m or tilted past evaluation.max_tilt_rad " +
                                                   number(e.max_tilt_rad) + " rad";
    return {"The robot fell at t = " + figure(s, "fell_at_s") + " s: " + why + ".", false};
  }
  const std::string ran = figure(s, "sim_time_s") + " s";
  switch (config.scenario) {
    case ScenarioKind::kLocomotion:
      return {"Walked " + ran + " without a fall, at " + figure(s, "vx_mean_mps") + " m/s against " + figure(s, "vx_cmd_mps") +
                  " m/s commanded.",
              true};
    case ScenarioKind::kStand: return {"Stood " + ran + " without a fall.", true};
    case ScenarioKind::kSwingLeg: {
      const nlohmann::json e = s.value("foot_error_max_m", nlohmann::json());
      char mm[32] = "?";
      if (e.is_number()) std::snprintf(mm, sizeof mm, "%.4g", kMmPerM * e.get<double>());
      return {"Traced the foot's circle for " + ran + ", the foot at most " + mm + " mm off it.", true};
    }
  }
  return {"The run finished.", true};
}

// The handful of figures a run is judged by, each naming the summary keys it shows.
std::string key_figures(const RunConfig& config, const Summary& s) {
  struct Row {
    std::string label, value;
    std::vector<const char*> keys;
  };
  std::vector<Row> rows;
  const auto has = [&](std::initializer_list<const char*> keys) {
    return std::all_of(keys.begin(), keys.end(), [&](const char* k) { return s.contains(k); });
  };
  if (config.scenario == ScenarioKind::kLocomotion) {
    if (has({"vx_mean_mps", "vx_cmd_mps"}))
      rows.push_back({"forward velocity", figure(s, "vx_mean_mps") + " m/s against " + figure(s, "vx_cmd_mps") + " m/s commanded",
                      {"vx_mean_mps", "vx_cmd_mps"}});
    if (has({"vx_rms_error_mps"}))
      rows.push_back({"velocity tracking error", figure(s, "vx_rms_error_mps") + " m/s RMS", {"vx_rms_error_mps"}});
    if (has({"yaw_rate_mean_rps", "yaw_rate_cmd_rps"}))
      rows.push_back({"yaw rate", figure(s, "yaw_rate_mean_rps") + " rad/s against " + figure(s, "yaw_rate_cmd_rps") +
                                      " rad/s commanded",
                      {"yaw_rate_mean_rps", "yaw_rate_cmd_rps"}});
    if (has({"base_height_mean_m", "base_height_std_m", "height_ref_mean_m"}))
      rows.push_back({"body height", figure(s, "base_height_mean_m") + " m (std " + figure(s, "base_height_std_m") +
                                         " m) against " + figure(s, "height_ref_mean_m") + " m commanded",
                      {"base_height_mean_m", "base_height_std_m", "height_ref_mean_m"}});
    if (has({"touchdowns", "late_touchdowns", "early_contacts", "lost_contacts"}))
      rows.push_back({"contacts", figure(s, "touchdowns") + " touchdowns, " + figure(s, "late_touchdowns") + " late; " +
                                      figure(s, "early_contacts") + " early and " + figure(s, "lost_contacts") + " lost contacts",
                      {"touchdowns", "late_touchdowns", "early_contacts", "lost_contacts"}});
    if (has({"touchdown_error_ms_mean", "touchdown_error_ms_max"}))
      rows.push_back({"touchdown timing", figure(s, "touchdown_error_ms_mean") + " ms mean, " +
                                              figure(s, "touchdown_error_ms_max") + " ms at most off the gait's plan",
                      {"touchdown_error_ms_mean", "touchdown_error_ms_max"}});
    if (s.contains("gait_changes") && s["gait_changes"].is_array()) {
      std::string gaits;
      for (const nlohmann::json& g : s["gait_changes"])
        if (g.is_object() && g.contains("gait") && g["gait"].is_string()) gaits += (gaits.empty() ? "" : ", ") + g["gait"].get<std::string>();
      rows.push_back({"gait changes", std::to_string(s["gait_changes"].size()) + (gaits.empty() ? "" : " (" + gaits + ")"),
                      {"gait_changes"}});
    }
    if (has({"mpc_solves", "mpc_solve_ms_p50", "mpc_solve_ms_p99", "mpc_failures", "mpc_fallbacks", "mpc_budget_overruns"}))
      rows.push_back({"MPC", figure(s, "mpc_solves") + " solves, " + figure(s, "mpc_solve_ms_p50") + " ms median, " +
                                 figure(s, "mpc_solve_ms_p99") + " ms p99; " + figure(s, "mpc_failures") + " failures, " +
                                 figure(s, "mpc_fallbacks") + " fallbacks, " + figure(s, "mpc_budget_overruns") +
                                 " over budget",
                      {"mpc_solves", "mpc_solve_ms_p50", "mpc_solve_ms_p99", "mpc_failures", "mpc_fallbacks",
                       "mpc_budget_overruns"}});
  } else if (config.scenario == ScenarioKind::kStand) {
    if (has({"base_height_mean_m", "base_height_std_m"}))
      rows.push_back({"body height", figure(s, "base_height_mean_m") + " m (std " + figure(s, "base_height_std_m") + " m)",
                      {"base_height_mean_m", "base_height_std_m"}});
    if (has({"max_foot_slide_m"})) rows.push_back({"foot slide", figure(s, "max_foot_slide_m") + " m at most", {"max_foot_slide_m"}});
  } else {
    if (has({"foot_error_max_m", "foot_error_rms_m"}))
      rows.push_back({"foot error", figure(s, "foot_error_max_m") + " m at most, " + figure(s, "foot_error_rms_m") + " m RMS",
                      {"foot_error_max_m", "foot_error_rms_m"}});
    if (has({"torque_max_nm", "saturated_steps"}))
      rows.push_back({"torque", figure(s, "torque_max_nm") + " Nm at most; " + figure(s, "saturated_steps") + " saturated steps",
                      {"torque_max_nm", "saturated_steps"}});
  }
  if (config.scenario != ScenarioKind::kSwingLeg && has({"max_tilt_rad"}))
    rows.push_back({"largest tilt", figure(s, "max_tilt_rad") + " rad", {"max_tilt_rad"}});
  if (has({"sim_time_s", "wall_time_s", "real_time_factor", "cpu_time_s"}))
    rows.push_back({"time", figure(s, "sim_time_s") + " s simulated in " + figure(s, "wall_time_s") + " s wall (" +
                                figure(s, "real_time_factor") + "x real time), " + figure(s, "cpu_time_s") + " s CPU",
                    {"sim_time_s", "wall_time_s", "real_time_factor", "cpu_time_s"}});
  std::string out = "<table class=\"key-figures\" id=\"key-figures\">\n";
  for (const Row& r : rows) {
    std::string keys;
    for (const char* k : r.keys) keys += (keys.empty() ? "" : ", ") + std::string(k);
    out += "<tr><th>" + html_escape(r.label) + "</th><td>" + html_escape(r.value) + "</td><td class=\"note\">" +
           html_escape(keys) + "</td></tr>\n";
  }
  return out + "</table>\n";
}

// summary.json's "segments" (app/scenarios/segment_stats.h): one row per command segment,
// the command first, then the means and errors after the settle time.
std::string segment_table(const Summary& summary) {
  if (!summary.contains("segments") || !summary["segments"].is_array() || summary["segments"].empty()) return "";
  // 4 significant digits: a table to read across segments (summary.json keeps every digit).
  const auto cell = [](const nlohmann::json& v) {
    if (!v.is_number_float() || !std::isfinite(v.get<double>())) return "<td>" + json_cell(v) + "</td>";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v.get<double>());
    return "<td>" + std::string(buf) + "</td>";
  };
  std::string out = "<section id=\"segments-section\"><h2>Per-segment figures</h2>\n<p class=\"note\">One row per command "
                    "segment (locomotion.commands), every key of the command resolved. The statistics start " +
                    html_escape(number(summary.value("segment_settle_s", 0.0))) +
                    " s (segment_settle_s) after the segment starts; a shorter segment has none. Velocities in the heading "
                    "frame; height: base origin above the terrain under it; errors: mean minus command.</p>\n"
                    "<div class=\"table-wrap\"><table class=\"segments\" id=\"segments\">\n<tr><th>t from, s</th><th>t to, s</th>"
                    "<th>gait</th><th>vx cmd, m/s</th><th>vy cmd, m/s</th><th>wz cmd, rad/s</th><th>height cmd, m</th>"
                    "<th>pitch cmd, rad</th><th>n</th><th>vx mean, m/s</th><th>vx error, m/s</th><th>vy mean, m/s</th>"
                    "<th>vy error, m/s</th><th>yaw rate mean, rad/s</th><th>yaw rate error, rad/s</th><th>height mean, m</th>"
                    "<th>height error, m</th><th>velocity RMS error, m/s</th></tr>\n";
  for (const nlohmann::json& seg : summary["segments"]) {
    const nlohmann::json command = seg.value("command", nlohmann::json::object());
    out += "<tr class=\"segment\">";
    for (const char* k : {"t_from_s", "t_to_s"}) out += cell(seg.value(k, nlohmann::json()));
    for (const char* k : {"gait", "vx_mps", "vy_mps", "wz_rps", "body_height_m", "body_pitch_rad"})
      out += cell(command.value(k, nlohmann::json()));
    for (const char* k : {"n_samples", "vx_mean_mps", "vx_error_mps", "vy_mean_mps", "vy_error_mps", "yaw_rate_mean_rps",
                          "yaw_rate_error_rps", "height_mean_m", "height_error_m", "velocity_rms_error_mps"})
      out += cell(seg.value(k, nlohmann::json()));
    out += "</tr>\n";
  }
  return out + "</table></div></section>\n";
}

std::vector<std::string> plot_files(const fs::path& out_dir) {
  std::vector<std::string> plots;
  for (const fs::directory_entry& e : fs::directory_iterator(out_dir))
    if (e.is_regular_file() && e.path().extension() == ".png") plots.push_back(e.path().filename().string());
  std::sort(plots.begin(), plots.end());
  return plots;
}

// The video, when the run made one inside the out directory.
std::string video_file(const fs::path& out_dir, const Summary& summary) {
  if (!summary.contains("video") || !summary["video"].is_object()) return "";
  const nlohmann::json& file = summary["video"].value("file", nlohmann::json());
  if (!file.is_string()) return "";
  const fs::path p = fs::path(file.get<std::string>());
  const fs::path rel = p.is_absolute() ? p.lexically_relative(fs::absolute(out_dir)) : p;
  if (rel.empty() || *rel.begin() == ".." || !fs::is_regular_file(out_dir / rel)) return "";
  return rel.generic_string();
}

std::string page(const fs::path& out_dir, const RunConfig& config, const Summary& summary, const Timeline& tl,
                 const std::string& config_text, bool replay) {
  const std::string title = fs::path(summary.value("config_path", std::string("run"))).filename().string() + " @ " +
                            summary.value("git_revision", std::string("?"));
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n" + csp_meta() +
                  "<title>quadsim report: " + html_escape(title) + "</title>\n<link rel=\"stylesheet\" href=\"report/report.css\">\n";
  // First of all scripts: catches errors of every later one for the page's self-check.
  h += "<script src=\"report/errors.js\"></script>\n</head>\n<body>\n";
  h += "<header><h1>quadsim report</h1><p>" + html_escape(title) + "</p></header>\n<main>\n";
  // First what a reader judges the run by: the verdict and its figures; the rest below, by topic.
  const auto [sentence, good] = verdict(config, summary);
  h += std::string("<section id=\"verdict\"><p class=\"outcome ") + (good ? "ok" : "bad") + "\" id=\"outcome\">" +
       html_escape(sentence) + "</p>\n";
  const nlohmann::json video_error = summary.contains("video") && summary["video"].is_object()
                                         ? summary["video"].value("error", nlohmann::json()) : nlohmann::json();
  if (video_error.is_string() && !video_error.get<std::string>().empty())
    h += "<p class=\"outcome bad\">The video failed: " + html_escape(video_error.get<std::string>()) + "</p>\n";
  h += key_figures(config, summary) + "</section>\n";
  if (replay) {
    h += R"(<section id="replay-section"><h2>3D replay</h2>
<div id="viewport"></div>
<div id="controls">
<button id="play" type="button">Play</button>
<button id="step-back" type="button" title="previous log row">&#9664;|</button>
<button id="step-forward" type="button" title="next log row">|&#9654;</button>
<label>speed <select id="speed"><option>0.1</option><option>0.25</option><option>0.5</option><option selected>1</option><option>2</option><option>4</option></select></label>
<input id="slider" type="range" min="0" max="1000" step="1" value="0">
<span id="time-display">t = 0.000 s</span>
</div>
<div id="toggles">
<label><input type="checkbox" id="follow" checked> follow camera</label>
</div>
<div id="events-strip"></div>
<p class="note" id="replay-note"></p>
</section>
)";
  } else {
    h += "<section id=\"replay-section\"><h2>3D replay</h2><p class=\"note\">No replay: this scenario's log carries no "
         "base pose (the single-leg experiment).</p></section>\n";
  }
  h += "<section id=\"summary-section\"><h2>Summary, by topic</h2>\n" + summary_sections(summary) + "</section>\n";
  h += segment_table(summary);
  h += "<section><h2>Events</h2>\n<table class=\"events\" id=\"timeline\"><tr><th>t, s</th><th>kind</th><th>event</th></tr>\n";
  for (const Event& e : tl.events)
    h += "<tr class=\"event-" + html_escape(e.kind) + "\" data-kind=\"" + html_escape(e.kind) + "\" data-t=\"" +
         number(e.t_s) + "\"><td>" + number(e.t_s) + "</td><td>" + html_escape(e.kind) + "</td><td>" + html_escape(e.text) +
         "</td></tr>\n";
  h += "</table>\n";
  for (const std::string& n : tl.notes) h += "<p class=\"note\">" + html_escape(n) + "</p>\n";
  h += "</section>\n";
  const std::string video = video_file(out_dir, summary);
  if (!video.empty()) h += "<section><h2>Video</h2><video controls src=\"" + file_url(video) + "\"></video></section>\n";
  const std::vector<std::string> plots = plot_files(out_dir);
  if (!plots.empty()) {
    h += "<section><h2>Plots</h2>\n<div class=\"plots\">\n";
    for (const std::string& p : plots) {
      // The vector version the plot scripts write beside each PNG, linked when it is there.
      const std::string svg = fs::path(p).replace_extension(".svg").string();
      const std::string svg_link = fs::is_regular_file(out_dir / svg)
                                       ? " (<a class=\"svg\" href=\"" + file_url(svg) + "\">SVG</a>)" : std::string();
      h += "<figure><a href=\"" + file_url(p) + "\"><img src=\"" + file_url(p) + "\" alt=\"" + html_escape(p) +
           "\"></a><figcaption><a class=\"png\" href=\"" + file_url(p) + "\">" + html_escape(p) + "</a>" + svg_link +
           "</figcaption></figure>\n";
    }
    h += "</div></section>\n";
  }
  h += "<section><h2>Configuration</h2><details><summary>config.resolved.yaml (every value, defaults included)</summary><pre>" +
       html_escape(config_text) + "</pre></details></section>\n";
  h += "</main>\n<pre id=\"quadsim-test\" hidden></pre>\n";
  if (replay) {
    for (const char* s : {"three.min.js", "OrbitControls.js", "scene.js", "log.js", "replay.js"})
      h += std::string("<script src=\"report/") + s + "\"></script>\n";
  }
  return h + "</body>\n</html>\n";
}

void write_report_impl(const fs::path& out_dir, const RunConfig& config, const Summary& summary) {
  // Everything read and made first: a bad input leaves nothing written.
  const Log log = report::read_log(out_dir / "log.csv");
  const bool replay = log.find("base_x_m") >= 0 && log.find("base_yaw_rad") >= 0;
  const Timeline tl = report::timeline(config, summary, log);
  const std::string scene = replay ? scene_js(config, log, tl) : std::string();
  const std::string log_data = replay ? report::log_js(log, config.log.rate_hz) : std::string();
  const fs::path resolved = out_dir / "config.resolved.yaml";
  const std::string config_text = fs::exists(resolved) ? read_file(resolved) : std::string();
  const std::string html = page(out_dir, config, summary, tl, config_text, replay);
  const fs::path assets = out_dir / kReportAssetsDir;
  write_report_assets(assets);
  if (replay) {
    write_file_atomically(assets / "scene.js", scene);
    write_file_atomically(assets / "log.js", log_data);
  }
  write_file_atomically(out_dir / kReportFileName, html);
}

}  // namespace

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string file_url(std::string_view relative_path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "./";
  for (const char c : relative_path) {
    const auto u = static_cast<unsigned char>(c);
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (alnum || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      out += c;
    } else {
      out += '%';
      out += kHex[u >> 4];
      out += kHex[u & 0xF];
    }
  }
  return out;
}

std::string csp_meta() {
  return std::string("<meta http-equiv=\"Content-Security-Policy\" content=\"") + kReportContentSecurityPolicy + "\">\n";
}

void write_report_assets(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_symlink(dir, ec)) throw OutputError(dir.string() + ": is a symbolic link; the report is not written through it");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot create: " + ec.message());
  // Copied, never fetched: the page works offline.
  for (const char* file : {"three.min.js", "examples/js/controls/OrbitControls.js"}) {
    const fs::path from = fs::path(kThreeDir) / file;
    std::ifstream in(from, std::ios::binary);
    if (!in)
      throw OutputError("report: " + from.string() + " is missing; install Debian's libjs-three (scripts/setup.sh)");
    std::stringstream s;
    s << in.rdbuf();
    write_file_atomically(dir / from.filename(), s.str());
  }
  write_file_atomically(dir / "errors.js", kEmbeddedErrorsJs);
  write_file_atomically(dir / "replay.js", kEmbeddedReplayJs);
  write_file_atomically(dir / "report.css", kEmbeddedReportCss);
}

void write_report(const fs::path& out_dir, const RunConfig& config, const Summary& summary) {
  try {
    write_report_impl(out_dir, config, summary);
  } catch (const InputError& e) {
    // During a run every input has loaded already; one gone since is an output failure of the report.
    throw OutputError(std::string("report: ") + e.what());
  }
}

void write_report_from_dir(const fs::path& out_dir) {
  for (const char* f : {"summary.json", "config.resolved.yaml", "log.csv"})
    if (!fs::is_regular_file(out_dir / f))
      throw input_error(out_dir.string(), "report", std::string("not a finished run's out directory (no ") + f + ")");
  Summary summary;
  try {
    summary = nlohmann::json::parse(read_file(out_dir / "summary.json"));
  } catch (const nlohmann::json::exception& e) {
    throw input_error((out_dir / "summary.json").string(), "json", e.what());
  }
  check_summary(out_dir / "summary.json", summary);
  const RunConfig config = load_run_config(out_dir / "config.resolved.yaml");
  const OutDirLock lock(out_dir);  // not while a run writes there
  write_report_impl(out_dir, config, summary);
}

}  // namespace quadsim::app
