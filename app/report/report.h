// A run's HTML report: one page, report.html in the out directory, that shows
// the summary, the resolved config, the plots, the video, an event timeline and
// an interactive 3D replay (three.js), and works offline from file://.
//
// Beside the page, in <out>/report/: three.min.js and OrbitControls.js copied
// from Debian's libjs-three (kThreeDir), the page's own errors.js, replay.js and
// report.css (app/report/, embedded at build time), scene.js (the robot's URDF
// geometry, the terrain, the events; window.QUADSIM_SCENE) and log.js (the log
// channels the replay needs, as columns; window.QUADSIM_LOG). Scripts assign
// globals because a page on file:// cannot fetch() files beside it.
//
// The replay poses the URDF tree by forward kinematics from the logged base
// pose and joint angles, interpolating between log rows: the log rate
// (log.rate_hz, 100 Hz by default) bounds what it can show (docs/guides/report.md).
//
// The HTML is app/report/report.cc; the data files and the timeline app/report/report_data.cc.
//
// What throws: OutputError when a file cannot be written (as every output of a
// run) or libjs-three is missing; InputError (write_report_from_dir) when the
// directory is not a finished run's, its inputs (robot, URDF) cannot be read,
// a key of summary.json the page reads has the wrong type, or a row of log.csv
// is not one number per column; nothing is written then.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "app/config/run_config.h"
#include "app/outputs/summary.h"

namespace quadsim::app {

// Where Debian's libjs-three installs three.js (revision 111, global THREE).
inline constexpr const char* kThreeDir = "/usr/share/javascript/three";
// The page's name in an out directory, and the folder of what it loads.
inline constexpr const char* kReportFileName = "report.html";
inline constexpr const char* kReportAssetsDir = "report";

// Writes report.html and report/ into out_dir from the run's config and
// summary (not yet on disk when a run calls it) and the log, plots and video
// in out_dir.
void write_report(const std::filesystem::path& out_dir, const RunConfig& config, const Summary& summary);

// `quadsim report OUT_DIR`: the same from what a finished run left
// (summary.json, config.resolved.yaml, log.csv). InputError when one is missing.
void write_report_from_dir(const std::filesystem::path& out_dir);

// sweep_report.html in a sweep's out directory from its sweep.json document:
// counts, plots (sweep_*.png, linking the SVG), and the table, sortable and
// filterable (app/report/sweep.js), each id linking to the point's report.html.
void write_sweep_report(const std::filesystem::path& out_dir, const Summary& sweep);

// What both pages may load: their own files beside them, nothing inline (a string
// from a config, summary or sweep file that escaped its escaping could not run),
// nothing from elsewhere. 'self' on file:// is the page's own directory tree.
inline constexpr const char* kReportContentSecurityPolicy =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; media-src 'self'; "
    "base-uri 'none'; form-action 'none'";

// For other pages (a sweep's report): the shared assets (three.js,
// OrbitControls, report.css, errors.js, replay.js) into dir; HTML escaping
// (& < > " '); a file in the page's directory as a relative URL ("./", every
// byte but letters, digits and -._~/ percent-encoded, so a name is never a
// scheme such as javascript:); the policy's <meta> element.
void write_report_assets(const std::filesystem::path& dir);
std::string html_escape(std::string_view text);
std::string file_url(std::string_view relative_path);
std::string csp_meta();

}  // namespace quadsim::app
