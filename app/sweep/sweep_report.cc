// sweep_report.html: one page for a sweep (app/report/report.h).
#include <algorithm>
#include <filesystem>
#include <string>

#include "app/outputs/output_file.h"
#include "app/report/report.h"
#include "app/report/report_assets.h"
#include "app/run/run.h"

namespace quadsim::app {

namespace {

namespace fs = std::filesystem;

// JSON in the page's data block: every < > & as its \u escape (valid JSON, inside strings only), so no
// text in it can end the block or open a comment or tag there.
std::string html_safe_json(const Summary& data) {
  std::string out;
  // A name that is not UTF-8 shows as U+FFFD rather than failing the page.
  for (const char c : data.dump(-1, ' ', false, Summary::error_handler_t::replace)) {
    switch (c) {
      case '<': out += "\\u003c"; break;
      case '>': out += "\\u003e"; break;
      case '&': out += "\\u0026"; break;
      default: out += c;
    }
  }
  return out;
}

// A count from sweep.json as the page shows it.
std::string count(const Summary& counts, const char* key) { return html_escape(counts.value(key, Summary()).dump()); }

}  // namespace

void write_sweep_report(const fs::path& out_dir, const Summary& sweep) {
  Summary data = sweep;
  for (auto& p : data["points"])
    p["has_report"] = fs::exists(out_dir / "points" / p["id"].get<std::string>() / kReportFileName);
  const fs::path assets = out_dir / kReportAssetsDir;
  std::error_code ec;
  fs::create_directories(assets, ec);
  if (ec) throw OutputError("cannot create " + assets.string() + ": " + ec.message());
  write_file_atomically(assets / "report.css", kEmbeddedReportCss);
  write_file_atomically(assets / "sweep.js", kEmbeddedSweepJs);
  write_file_atomically(assets / "errors.js", kEmbeddedErrorsJs);

  const std::string name = fs::path(sweep.value("sweep_file", std::string("sweep"))).filename().string();
  const Summary& c = sweep["counts"];
  // errors.js first: it catches the errors of every later script for the self-check.
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n" + csp_meta() + "<title>" +
                     html_escape(name) + " - quadsim sweep</title>\n<link rel=\"stylesheet\" href=\"report/report.css\">\n"
                     "<script src=\"report/errors.js\"></script>\n</head>\n<body>\n";
  html += "<h1>Sweep " + html_escape(name) + "</h1>\n<p>Base scenario <code>" +
          html_escape(sweep.value("base", std::string())) + "</code>; sweep file <code>" +
          html_escape(sweep.value("sweep_file", std::string())) + "</code>; planned by quadsim " +
          html_escape(sweep.value("planned_by", std::string())) + ", aggregated by " + html_escape(git_revision()) + ".</p>\n";
  html += "<p>" + count(c, "done") + " of " + count(c, "points") + " points done: " + count(c, "exit_ok") + " ran to the end, " +
          count(c, "failed") + " exited non-zero (fell, diverged, crashed or timed out), " + count(c, "succeeded") +
          " succeeded" + (sweep.value("success_criterion", std::string()).empty()
                              ? std::string(" (exit code 0)")
                              : " (<code>" + html_escape(sweep["success_criterion"].get<std::string>()) + "</code>)") +
          ", " + count(c, "not_done") + " not done. Table: <a href=\"sweep.csv\">sweep.csv</a>, <a href=\"sweep.json\">sweep.json</a>.</p>\n";
  html += "<h2>Plots</h2>\n<div class=\"plots\">\n";
  std::vector<std::string> plots;
  for (const auto& e : fs::directory_iterator(out_dir, ec))
    if (e.path().extension() == ".png" && e.path().filename().string().rfind("sweep_", 0) == 0)
      plots.push_back(e.path().filename().string());
  std::sort(plots.begin(), plots.end());
  for (const auto& png : plots) {
    const std::string svg = fs::path(png).replace_extension(".svg").string();
    html += "<figure><a href=\"" + file_url(svg) + "\"><img src=\"" + file_url(png) + "\" alt=\"" + html_escape(png) +
            "\"></a><figcaption>" + html_escape(png) + " (click for SVG)</figcaption></figure>\n";
  }
  if (plots.empty()) html += "<p>No plots (see the sweep's stderr: matplotlib missing, or no numeric metric).</p>\n";
  html += "</div>\n<h2>Points</h2>\n<p>Filter <input id=\"filter\" type=\"search\" placeholder=\"any text in a row\"> "
          "<select id=\"status\"><option value=\"all\">all</option><option value=\"ok\">ran to the end</option>"
          "<option value=\"failed\">exited non-zero</option><option value=\"success\">succeeded</option>"
          "<option value=\"no_success\">did not succeed</option></select> <span id=\"count\"></span>. "
          "Click a heading to sort; an id links to that point's own report.html when it has one. A sweep writes "
          "them only with <code>report: true</code>; for any other point, <code>quadsim report " +
          html_escape((out_dir / "points").string()) + "/&lt;id&gt;</code> writes it (hover an id for its command), "
          "and <code>quadsim sweep aggregate " + html_escape(out_dir.string()) + "</code> then links it here.</p>\n"
          "<div class=\"table-wrap\"><table id=\"sweep-table\" class=\"summary\"></table></div>\n"
          "<pre id=\"quadsim-test\" hidden></pre>\n"
          // Data, not script: the browser never runs a JSON block, and the policy allows no inline script.
          "<script type=\"application/json\" id=\"quadsim-sweep-data\">" +
          html_safe_json(data) + "</script>\n<script src=\"report/sweep.js\"></script>\n</body>\n</html>\n";
  write_file_atomically(out_dir / "sweep_report.html", html);
}

}  // namespace quadsim::app
