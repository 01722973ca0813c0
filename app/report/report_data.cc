// The run report's data: the log as columns, log.js, scene.js and the event timeline.
#include "app/report/report_data.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "app/render/meshes.h"
#include "app/outputs/csv_log.h"
#include "core/input_error.h"
#include "sim/terrain.h"
#include "sim/urdf.h"

namespace quadsim::app::report {
namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, kJointsPerLeg> kJointLabels = {"abduction", "hip", "knee"};
// Terrain relief is sampled this far around the base's path, and at most this finely.
constexpr double kTerrainMargin_m = 2.0;
constexpr double kTerrainMinSpacing_m = 0.02;
constexpr double kStepTerrainSpacing_m = 0.05;  // a step's edge is a ramp this wide in the replay
constexpr int kMaxTerrainSamplesPerSide = 400;
// The timeline lists at most this many contact events of each kind; the rest are counted.
constexpr int kMaxListedContactEvents = 200;
// A gait switch within this of its request is "as requested" (a physics step is 1e-3 s or more).
constexpr double kSameInstant_s = 1e-6;

// The channels the replay uses; the others (velocities, torques, references of the
// controller) stay in log.csv only, to keep log.js small.
bool replay_channel(const std::string& c) {
  static const char* const kExact[] = {"time_s",        "base_x_m",       "base_y_m",    "base_z_m",
                                       "base_roll_rad", "base_pitch_rad", "base_yaw_rad", "base_vx_mps",
                                       "cmd_vx_mps",    "cmd_vy_mps",     "cmd_wz_rps"};
  for (const char* e : kExact)
    if (c == e) return true;
  static const char* const kSuffixes[] = {"_q_rad", "_contact_bool", "_stance_bool", "_N", "_m"};
  const bool leg = c.size() > 3 && c[2] == '_';
  if (!leg || c.find("_q_ref_") != std::string::npos || c.find("scheduled") != std::string::npos) return false;
  for (const char* s : kSuffixes)
    if (c.ends_with(s)) return true;
  return false;
}

std::string number6(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

nlohmann::json pose_json(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return {{"p", {T.translation().x(), T.translation().y(), T.translation().z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}

// The URDF tree as the page's forward kinematics needs it; meshes as triangles.
nlohmann::json robot_json(const RobotDescription& robot, const sim::RobotConfig& config) {
  std::map<std::string, std::string> channel_of_joint;
  for (Leg leg : kAllLegs)
    for (std::size_t k = 0; k < kJointsPerLeg; ++k)
      channel_of_joint[config.legs[index(leg)].joints[k]] = std::string(name(leg)) + "_" + kJointLabels[k] + "_q_rad";
  nlohmann::json meshes = nlohmann::json::array();
  std::map<fs::path, int> mesh_index;
  nlohmann::json links = nlohmann::json::array();
  for (const LinkDescription& link : robot.links) {
    nlohmann::json visuals = nlohmann::json::array();
    for (const Shape& s : link.visuals) {
      nlohmann::json v = pose_json(s.T_LS);
      v["rgba"] = {s.rgba[0], s.rgba[1], s.rgba[2], s.rgba[3]};
      switch (s.type) {
        case Shape::Type::kBox: v["type"] = "box"; v["size"] = {s.box_size.x(), s.box_size.y(), s.box_size.z()}; break;
        case Shape::Type::kCylinder: v["type"] = "cylinder"; v["radius"] = s.radius; v["length"] = s.length; break;
        case Shape::Type::kSphere: v["type"] = "sphere"; v["radius"] = s.radius; break;
        case Shape::Type::kMesh: {
          auto [it, added] = mesh_index.try_emplace(s.mesh, static_cast<int>(meshes.size()));
          if (added) {
            nlohmann::json parts = nlohmann::json::array();
            std::vector<render::MeshTriangles> triangles;
            try {
              triangles = render::load_mesh(s.mesh);
            } catch (const render::RenderError& e) {
              throw input_error(s.mesh.string(), "link " + link.name, e.what());
            }
            for (const render::MeshTriangles& m : triangles) {
              // 6 significant digits (sub-micrometre on a robot's parts) keep scene.js a third the size.
              std::vector<double> positions;
              positions.reserve(m.positions.size());
              for (float x : m.positions) positions.push_back(std::strtod(number6(x).c_str(), nullptr));
              parts.push_back({{"positions", positions}, {"rgba", {m.rgba[0], m.rgba[1], m.rgba[2], m.rgba[3]}}});
            }
            meshes.push_back({{"file", s.mesh.filename().string()}, {"parts", parts}});
          }
          v["type"] = "mesh";
          v["mesh"] = it->second;
          v["scale"] = {s.mesh_scale.x(), s.mesh_scale.y(), s.mesh_scale.z()};
          break;
        }
      }
      visuals.push_back(v);
    }
    links.push_back({{"name", link.name}, {"parent_joint", link.parent_joint}, {"visuals", visuals}});
  }
  nlohmann::json joints = nlohmann::json::array();
  for (const JointDescription& j : robot.joints) {
    nlohmann::json o = pose_json(j.T_PJ);
    o["name"] = j.name;
    o["parent"] = j.parent_link;
    o["child"] = j.child_link;
    o["movable"] = j.type != JointDescription::Type::kFixed;
    o["axis"] = {j.axis_J.x(), j.axis_J.y(), j.axis_J.z()};
    const auto it = channel_of_joint.find(j.name);
    o["channel"] = it == channel_of_joint.end() ? nlohmann::json(nullptr) : nlohmann::json(it->second);
    joints.push_back(o);
  }
  nlohmann::json feet = nlohmann::json::object();
  for (Leg leg : kAllLegs) feet[std::string(name(leg))] = config.legs[index(leg)].foot;
  return {{"name", robot.name}, {"links", links}, {"joints", joints}, {"meshes", meshes}, {"feet", feet},
          {"foot_radius_m", config.foot_radius_m}};
}

// Heights on a grid around the base's path, from sim::terrain_height (as the video's renderer draws it).
nlohmann::json terrain_json(const RunConfig& config, const Log& log) {
  const sim::Terrain terrain = sim::build_terrain(config.terrain, config.seed);
  if (terrain.type == sim::Terrain::Type::kFlat) return {{"type", "flat"}};
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;
  const int ix = log.find("base_x_m"), iy = log.find("base_y_m");
  if (ix >= 0 && iy >= 0 && log.rows() > 0) {
    const auto [xa, xb] = std::minmax_element(log.columns[ix].begin(), log.columns[ix].end());
    const auto [ya, yb] = std::minmax_element(log.columns[iy].begin(), log.columns[iy].end());
    x_lo = *xa, x_hi = *xb, y_lo = *ya, y_hi = *yb;
  }
  x_lo -= kTerrainMargin_m, x_hi += kTerrainMargin_m, y_lo -= kTerrainMargin_m, y_hi += kTerrainMargin_m;
  const double side_m = std::max(x_hi - x_lo, y_hi - y_lo);
  double spacing_m = terrain.type == sim::Terrain::Type::kHeightField ? terrain.spacing_m : kStepTerrainSpacing_m;
  spacing_m = std::max({spacing_m, kTerrainMinSpacing_m, side_m / kMaxTerrainSamplesPerSide});
  const int nx = static_cast<int>(std::ceil((x_hi - x_lo) / spacing_m)) + 1;
  const int ny = static_cast<int>(std::ceil((y_hi - y_lo) / spacing_m)) + 1;
  std::vector<double> heights;
  heights.reserve(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) heights.push_back(sim::terrain_height(terrain, x_lo + i * spacing_m, y_lo + j * spacing_m));
  return {{"type", "grid"}, {"x0_m", x_lo}, {"y0_m", y_lo}, {"spacing_m", spacing_m}, {"nx", nx}, {"ny", ny},
          {"heights_m", heights}};
}

// Rising edges of a leg's 0/1 channel, as events.
void contact_events(const Log& log, const std::string& suffix, const std::string& kind, const std::string& what,
                    std::vector<Event>& events, int& total) {
  const int it = log.find("time_s");
  for (Leg leg : kAllLegs) {
    const int c = log.find(std::string(name(leg)) + suffix);
    if (c < 0 || it < 0) continue;
    for (std::size_t r = 1; r < log.rows(); ++r)
      if (log.columns[c][r] > 0.5 && log.columns[c][r - 1] <= 0.5) {
        if (++total <= kMaxListedContactEvents) events.push_back({log.columns[it][r], kind, std::string(name(leg)) + " " + what});
      }
  }
}

std::string fmt(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

}  // namespace

int Log::find(const std::string& name) const {
  const auto it = std::find(channels.begin(), channels.end(), name);
  return it == channels.end() ? -1 : static_cast<int>(it - channels.begin());
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw input_error(file.string(), "file", "cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Log read_log(const fs::path& file) {
  const std::string text = read_file(file);
  Log log;
  std::size_t at = text.find('\n');
  if (text.empty() || at == 0) throw input_error(file.string(), "header", "missing");
  std::istringstream header(text.substr(0, at));
  for (std::string name; std::getline(header, name, ',');) log.channels.push_back(name);
  log.columns.resize(log.channels.size());
  // Every whole line (ending in a newline) is a row of numbers, one a channel; the writer ends each
  // row with its newline, so only a last line without one is a row cut short (a killed run): dropped, and said.
  std::vector<double> row;
  for (std::size_t line_no = 2, begin = at + 1; begin < text.size(); ++line_no) {
    at = text.find('\n', begin);
    if (at == std::string::npos) {
      log.cut_short_row = true;
      break;
    }
    const std::string line = text.substr(begin, at - begin);
    const std::string where = "row " + std::to_string(line_no - 1) + " (line " + std::to_string(line_no) + ")";
    row.clear();
    for (std::size_t cell_begin = 0;;) {
      const std::size_t comma = std::min(line.find(',', cell_begin), line.size());
      const std::string cell = line.substr(cell_begin, comma - cell_begin);
      if (row.size() == log.channels.size())
        throw input_error(file.string(), where, "more cells than the header's " + std::to_string(log.channels.size()) +
                                                    " columns");
      const std::string column = "column " + std::to_string(row.size() + 1) + " (" + log.channels[row.size()] + ")";
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || end != cell.c_str() + cell.size())
        throw input_error(file.string(), where + ", " + column, "value '" + cell + "': expected a number");
      row.push_back(x);
      if (comma == line.size()) break;
      cell_begin = comma + 1;
    }
    if (row.size() != log.channels.size())
      throw input_error(file.string(), where, std::to_string(row.size()) + " cells: expected " +
                                                  std::to_string(log.channels.size()) + ", one for each header column");
    for (std::size_t c = 0; c < row.size(); ++c) log.columns[c].push_back(row[c]);
    begin = at + 1;
  }
  return log;
}

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.7g", x);
  return buf;
}

std::string log_js(const Log& log, double rate_hz) {
  std::string out = "window.QUADSIM_LOG = {\"rate_hz\": " + number(rate_hz) + ", \"rows\": " +
                    std::to_string(log.rows()) + ", \"channels\": {\n";
  bool first = true;
  for (std::size_t c = 0; c < log.channels.size(); ++c) {
    if (!replay_channel(log.channels[c])) continue;
    if (!first) out += ",\n";
    first = false;
    out += nlohmann::json(log.channels[c]).dump() + ": [";
    for (std::size_t r = 0; r < log.columns[c].size(); ++r) {
      if (r > 0) out += ',';
      out += number(log.columns[c][r]);
    }
    out += "]";
  }
  return out + "}};\n";
}

Timeline timeline(const RunConfig& config, const Summary& summary, const Log& log) {
  Timeline tl;
  if (config.scenario == ScenarioKind::kLocomotion) {
    const LocomotionConfig& lc = config.locomotion;
    // Gait changes as the controller made them (summary.json's gait_changes); a summary from before those were recorded: the config's schedule.
    const bool seen = summary.contains("gait_changes") && summary["gait_changes"].is_array();
    if (seen) {
      for (const nlohmann::json& g : summary["gait_changes"]) {
        const std::string gait = g.value("gait", std::string("?"));
        const double requested_s = g.value("requested_at_s", 0.0);
        const nlohmann::json& effect = g.value("in_effect_from_s", nlohmann::json());
        if (!effect.is_number()) {
          tl.events.push_back({requested_s, "gait", "gait " + gait + fmt(" requested at %.4g s; the run ended before the switch", requested_s)});
        } else if (effect.get<double>() - requested_s > kSameInstant_s) {
          tl.events.push_back({effect.get<double>(), "gait", "gait " + gait + fmt(" in effect (requested at %.4g s, switched at the next "
                                                                                   "instant with all four feet in stance, %.3g s later)",
                                                                                   requested_s, effect.get<double>() - requested_s)});
        } else {
          tl.events.push_back({effect.get<double>(), "gait", "gait " + gait + " in effect (as requested)"});
        }
      }
    } else {
      for (const GaitSegment& g : lc.gaits) tl.events.push_back({g.t_s, "gait", "gait " + g.gait.path.stem().string() + " (scheduled)"});
    }
    for (const CommandSegment& c : lc.commands)
      tl.events.push_back({c.t_s, "command", fmt("command vx %.3g m/s, vy %.3g m/s, wz %.3g rad/s", c.vx_mps, c.vy_mps, c.wz_rps)});
    for (const PushConfig& p : lc.pushes)
      tl.events.push_back({p.t_s, "push", fmt("push (%.4g, %.4g, %.4g) N", p.force_N.x(), p.force_N.y(), p.force_N.z()) +
                                              fmt(" for %.3g s", p.duration_s)});
    int early = 0, lost = 0;
    contact_events(log, "_early_contact_bool", "early_contact", "early contact", tl.events, early);
    contact_events(log, "_lost_contact_bool", "lost_contact", "lost contact", tl.events, lost);
    // The controller flags a contact event for one physics step; rows between log samples miss most of them.
    for (const auto& [key, seen] : {std::pair<const char*, int>{"early_contacts", early}, {"lost_contacts", lost}}) {
      const int counted = summary.value(key, 0);
      if (counted > seen)
        tl.notes.push_back(std::string("The summary counts ") + std::to_string(counted) + " " + key + "; the log shows " +
                           std::to_string(seen) + ": a contact event lasts one physics step and the log keeps one row in " +
                           std::to_string(log_decimation(config.log.rate_hz, config.physics.dt_s)) + " steps.");
    }
    if (early > kMaxListedContactEvents || lost > kMaxListedContactEvents)
      tl.notes.push_back("Contact events: " + std::to_string(early) + " early, " + std::to_string(lost) + " lost; the first " +
                         std::to_string(kMaxListedContactEvents) + " of each kind are listed.");
    tl.notes.push_back(std::string(seen ? "Gait changes are when the controller switched gait, from its gait at every physics "
                                          "step (summary.json gait_changes; the log has no gait column). "
                                        : "Gait changes are the config's schedule (this summary has no gait_changes, and the "
                                          "log no gait column): a change takes effect at the next instant with all four feet "
                                          "in stance, not at the time shown. ") +
                       "Command changes and pushes are the config's schedule, applied at their times; contact events are "
                       "rising edges of the log's early/lost-contact channels, at the log's rate.");
  } else {
    tl.notes.push_back("This scenario logs no gait, command, push or contact events.");
  }
  if (log.cut_short_row)
    tl.notes.push_back("log.csv ends in a row without its newline (the run was killed while writing it): that row is "
                       "left out; the replay ends at the last whole row.");
  auto at = [&](const char* key) { return summary.contains(key) && summary[key].is_number() ? summary[key].get<double>() : -1.0; };
  if (summary.value("fell", false)) tl.events.push_back({at("fell_at_s"), "fall", "fell (base too low or tilted)"});
  if (summary.value("diverged", false))
    tl.events.push_back({at("diverged_at_s"), "diverged", "diverged: " + summary.value("diverged_where", std::string())});
  if (summary.value("interrupted", false))
    tl.events.push_back({at("interrupted_at_s"), "interrupted",
                         "interrupted by " + (summary.contains("signal") && summary["signal"].is_string()
                                                  ? summary["signal"].get<std::string>() : std::string("a signal"))});
  std::stable_sort(tl.events.begin(), tl.events.end(), [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  return tl;
}

std::string scene_js(const RunConfig& config, const Log& log, const Timeline& tl) {
  const sim::RobotConfig robot = load_robot(config.robot.path);
  nlohmann::json scene = {{"robot", robot_json(sim::load_urdf(robot.urdf.path), robot)},
                          {"terrain", terrain_json(config, log)},
                          {"log_rate_hz", config.log.rate_hz},
                          {"duration_s", config.duration_s}};
  nlohmann::json pushes = nlohmann::json::array();
  if (config.scenario == ScenarioKind::kLocomotion)
    for (const PushConfig& p : config.locomotion.pushes)
      pushes.push_back({{"t_s", p.t_s}, {"duration_s", p.duration_s}, {"force_N", {p.force_N.x(), p.force_N.y(), p.force_N.z()}},
                        {"point_B_m", {p.point_B_m.x(), p.point_B_m.y(), p.point_B_m.z()}}});
  scene["pushes"] = pushes;
  nlohmann::json events = nlohmann::json::array();
  for (const Event& e : tl.events) events.push_back({{"t_s", e.t_s}, {"kind", e.kind}, {"text", e.text}});
  scene["events"] = events;
  return "window.QUADSIM_SCENE = " + scene.dump() + ";\n";
}

}  // namespace quadsim::app::report
