// The report pages' own sources (app/report/*.js, *.css), embedded into the
// binary by app/report/embed.cmake, so quadsim writes them beside report.html
// and sweep_report.html without the source tree.
#pragma once

#include <string_view>

namespace quadsim::app {

extern const std::string_view kEmbeddedReplayJs;   // replay.js: the run page's 3D replay and plots
extern const std::string_view kEmbeddedReportCss;  // report.css: both pages' style
extern const std::string_view kEmbeddedSweepJs;    // sweep.js: the sweep page's table and filters
extern const std::string_view kEmbeddedErrorsJs;   // errors.js: both pages' load-error banner

}  // namespace quadsim::app
