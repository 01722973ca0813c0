// Internal to the run report (app/report/report.cc): what its page and replay are
// made of, apart from the HTML. The log as columns, the replay's data files
// (log.js, scene.js) and the event timeline.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "app/config/run_config.h"
#include "app/outputs/summary.h"

namespace quadsim::app::report {

// log.csv as columns; a last row cut short (no newline: a killed run) is dropped.
struct Log {
  std::vector<std::string> channels;
  std::vector<std::vector<double>> columns;
  bool cut_short_row = false;  // the file ended in a row without its newline
  int find(const std::string& name) const;  // -1 if absent
  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
};
// Throws InputError when the file cannot be read, has no header, or a whole
// row is not one number per header column (naming the row and column).
Log read_log(const std::filesystem::path& file);
std::string read_file(const std::filesystem::path& file);

// A number as the page shows it (7 significant digits; "null" when not finite).
std::string number(double x);

struct Event {
  double t_s;
  std::string kind;  // gait, command, push, early_contact, lost_contact, fall, diverged, interrupted
  std::string text;
};
// The events, in time order, and what the timeline cannot show (said on the page).
struct Timeline {
  std::vector<Event> events;
  std::vector<std::string> notes;
};
Timeline timeline(const RunConfig& config, const Summary& summary, const Log& log);

// report/log.js: window.QUADSIM_LOG, the replay's channels as columns.
std::string log_js(const Log& log, double rate_hz);
// report/scene.js: window.QUADSIM_SCENE, the robot's URDF tree (meshes as
// triangles), the terrain around the base's path, pushes and events.
// Throws InputError when the robot, its URDF or a mesh cannot be read.
std::string scene_js(const RunConfig& config, const Log& log, const Timeline& timeline);

}  // namespace quadsim::app::report
