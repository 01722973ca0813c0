// The run report (app/report/report.h) in headless Chromium: a short trot's page
// loads from file:// without a console error, draws its 3D canvas, poses the
// robot where the log says, and its slider, step and overlay toggles work; a
// run that fell shows the fall in its timeline; `quadsim report` rebuilds a page.
//
// The page writes its self-check into <pre id="quadsim-test"> (app/report/replay.js);
// --dump-dom prints the DOM after the page ran, so no DevTools client is needed.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/report/report.h"
#include "chromium.h"
#include "quadsim_process.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using nlohmann::json;
using quadsim::test::QuadsimProcess;
using quadsim::test::read_text;

namespace {

// log.js keeps 7 significant digits; positions under 10 m round to 1e-6 m. (The page's
// FK of the URDF matched Bullet's link poses to 1e-7 m when measured.)
constexpr double kPoseTolerance_m = 1e-5;
// 7 digits of angles under pi.
constexpr double kAngleTolerance_rad = 1e-5;
// Ground plane and robot fill most of the default view; a blank canvas covers nothing.
constexpr double kMinCoveredFraction = 0.2;
// Virtual time the page gets before the DOM is dumped: it draws its first frame at load.
constexpr int kVirtualTimeBudget_ms = 5000;
// Wall-clock deadline of one chromium run (a loaded 2-core CI machine took 10 s).
constexpr double kChromiumDeadline_s = 180.0;
// A screenshot of the page is an image of this size at least (a blank PNG is a few kB).
constexpr std::uintmax_t kMinScreenshotBytes = 20000;
constexpr double kTrotDuration_s = 2.5;

struct LogColumns {
  std::map<std::string, std::vector<double>> c;
  std::size_t rows() const { return c.at("time_s").size(); }
};

LogColumns read_log(const fs::path& file) {
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::istringstream h(line);
  for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  LogColumns log;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string cell;
    for (std::size_t i = 0; i < names.size() && std::getline(r, cell, ','); ++i) log.c[names[i]].push_back(std::stod(cell));
  }
  return log;
}

// Runs quadsim to the end; its exit code.
int run_quadsim(const std::vector<std::string>& args, const fs::path& capture) {
  QuadsimProcess p(args, capture);
  REQUIRE(p.started());
  const int status = p.wait();
  INFO("stderr: " << p.err());
  REQUIRE(WIFEXITED(status));
  return WEXITSTATUS(status);
}

std::string page_url(const fs::path& out, const std::string& hash) {
  return "file://" + fs::absolute(out / "report.html").string() + (hash.empty() ? "" : "#" + hash);
}

// The DOM after the page ran; FAILS (never skips) when chromium cannot run.
std::string dump_dom_of(const std::string& url, const fs::path& scratch) {
  REQUIRE(fs::exists(quadsim::test::kChromium));
  const quadsim::test::ChromiumResult r =
      quadsim::test::run_chromium({"--window-size=1280,1000", "--virtual-time-budget=" + std::to_string(kVirtualTimeBudget_ms), "--dump-dom"},
                                  url, scratch / "dom.html", scratch / "chromium_stderr.txt", scratch / "profile",
                                  kChromiumDeadline_s);
  INFO("chromium stderr: " << read_text(scratch / "chromium_stderr.txt").substr(0, 4000));
  REQUIRE(r.started);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(r.exit_code == 0);
  std::printf("chromium --dump-dom took %.2f s wall\n", r.wall_s);
  return read_text(scratch / "dom.html");
}
std::string dump_dom(const fs::path& out, const std::string& hash, const fs::path& scratch) {
  return dump_dom_of(page_url(out, hash), scratch);
}

std::string unescape(std::string s) {
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (std::size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
  }
  return s;
}

// The page's self-check JSON.
json self_check(const std::string& dom) {
  const std::regex pre(R"re(<pre id="quadsim-test"[^>]*>([^<]*)</pre>)re");
  std::smatch m;
  INFO("DOM head: " << dom.substr(0, 2000));
  REQUIRE(std::regex_search(dom, m, pre));
  INFO("self-check: " << m[1].str());
  REQUIRE_FALSE(m[1].str().empty());
  return json::parse(unescape(m[1].str()));
}

// The first row at or after t_s where the leg is in swing (stance_bool 0).
std::size_t swing_row(const LogColumns& log, const std::string& leg, double t_s) {
  const std::vector<double>& t = log.c.at("time_s");
  const std::vector<double>& stance = log.c.at(leg + "_stance_bool");
  for (std::size_t i = 0; i + 1 < log.rows(); ++i)
    if (t[i] >= t_s && stance[i] < 0.5) return i;
  FAIL("no row with " << leg << " in swing after " << t_s << " s");
  return 0;
}

void check_pose(const json& pose, const LogColumns& log, std::size_t row) {
  INFO("page pose " << pose.dump() << " vs log row " << row << " (t = " << log.c.at("time_s")[row] << " s)");
  CHECK(std::abs(pose["t"].get<double>() - log.c.at("time_s")[row]) < 1e-9);
  const char* axes[] = {"x", "y", "z"};
  const char* angles[] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    CHECK(std::abs(pose["base_p_m"][i].get<double>() - log.c.at(std::string("base_") + axes[i] + "_m")[row]) < kPoseTolerance_m);
    CHECK(std::abs(pose["base_rpy_rad"][i].get<double>() - log.c.at(std::string("base_") + angles[i] + "_rad")[row]) <
          kAngleTolerance_rad);
  }
  // The feet: the page's forward kinematics of the URDF against Bullet's logged foot positions.
  for (const char* leg : {"FR", "FL", "RR", "RL"})
    for (int i = 0; i < 3; ++i)
      CHECK(std::abs(pose["feet_m"][leg][i].get<double>() - log.c.at(std::string(leg) + "_foot_" + axes[i] + "_m")[row]) <
            kPoseTolerance_m);
}

fs::path artifact(const std::string& name) {
  const fs::path dir = fs::path(QUADSIM_BINARY_DIR) / "artifacts";
  fs::create_directories(dir);
  return dir / name;
}

void screenshot(const fs::path& out, const std::string& hash, const fs::path& png, const fs::path& scratch) {
  fs::remove(png);
  const quadsim::test::ChromiumResult r = quadsim::test::run_chromium(
      {"--window-size=1280,1100", "--virtual-time-budget=" + std::to_string(kVirtualTimeBudget_ms), "--screenshot=" + png.string()},
      page_url(out, hash), scratch / "shot_stdout.txt", scratch / "shot_stderr.txt", scratch / "profile_shot", kChromiumDeadline_s);
  REQUIRE(r.started);
  REQUIRE_FALSE(r.timed_out);
  REQUIRE(fs::exists(png));
  CHECK(fs::file_size(png) > kMinScreenshotBytes);
  std::printf("report screenshot: %s\n", png.c_str());
}

}  // namespace

TEST_CASE("report browser: a trot's page loads clean, poses the robot as the log says, its controls work",
          "[report][browser]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_trot");
  const fs::path out = scratch / "out";
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/trot.yaml").string(), "--out", out.string(),
                       "--duration", std::to_string(kTrotDuration_s), "--quiet"},
                      scratch) == 0);
  for (const char* f : {"report.html", "report/three.min.js", "report/OrbitControls.js", "report/replay.js",
                        "report/report.css", "report/scene.js", "report/log.js"})
    REQUIRE(fs::is_regular_file(out / f));
  // Offline: every script and stylesheet the page names sits beside it.
  const std::string html = read_text(out / "report.html");
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  // The per-segment table: one row per command segment of trot.yaml (stand, then 0.5 m/s).
  const json summary = json::parse(read_text(out / "summary.json"));
  REQUIRE(summary["segments"].size() == 2);
  CHECK(html.find("<table class=\"segments\" id=\"segments\">") != std::string::npos);
  std::size_t segment_rows = 0;
  for (std::size_t p = html.find("<tr class=\"segment\">"); p != std::string::npos; p = html.find("<tr class=\"segment\">", p + 1))
    ++segment_rows;
  CHECK(segment_rows == summary["segments"].size());
  // Every plot's SVG, which the plot scripts write beside its PNG, is linked beside it (as ./name, app::file_url).
  int pngs = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(out)) {
    if (e.path().extension() != ".png") continue;
    ++pngs;
    const std::string name = e.path().filename().string();
    const std::string svg = e.path().stem().string() + ".svg";
    INFO("plot " << name);
    CHECK(html.find("href=\"./" + name + "\"") != std::string::npos);
    REQUIRE(fs::is_regular_file(out / svg));
    CHECK(html.find("<a class=\"svg\" href=\"./" + svg + "\">") != std::string::npos);
  }
  CHECK(pngs > 0);
  // The gait change as the controller made it, not only as scheduled.
  CHECK(html.find("gait trot in effect") != std::string::npos);

  // Two times with legs in swing (so every overlay has something to show), and one between rows.
  const LogColumns log = read_log(out / "log.csv");
  const std::size_t row_a = swing_row(log, "FR", 1.3);
  const std::size_t row_b = swing_row(log, "FL", log.c.at("time_s")[row_a] + 0.4);
  const double t_a = log.c.at("time_s")[row_a], t_b = log.c.at("time_s")[row_b];
  const double t_mid = 0.5 * (t_a + log.c.at("time_s")[row_a + 1]);
  char hash[128];
  std::snprintf(hash, sizeof hash, "t=%.10g,%.10g,%.10g&test=1", t_a, t_b, t_mid);
  const std::string dom = dump_dom(out, hash, scratch);
  const json check = self_check(dom);
  INFO("self-check: " << check.dump());

  REQUIRE(check.value("ready", false));
  CHECK(check["errors"].empty());
  CHECK(check["canvas"]["covered_fraction"].get<double>() > kMinCoveredFraction);
  CHECK(check["rows"].get<std::size_t>() == log.rows());
  CHECK(dom.find("id=\"segments\"") != std::string::npos);  // the table as Chromium parsed the page
  CHECK(dom.find("class=\"svg\"") != std::string::npos);
  REQUIRE(check["poses"].size() == 3);
  check_pose(check["poses"][0], log, row_a);
  check_pose(check["poses"][1], log, row_b);
  // Between rows the base is interpolated: halfway, the mean of the two rows.
  for (int i = 0; i < 3; ++i) {
    const std::string c = std::string("base_") + "xyz"[i] + "_m";
    CHECK(std::abs(check["poses"][2]["base_p_m"][i].get<double>() - 0.5 * (log.c.at(c)[row_a] + log.c.at(c)[row_a + 1])) <
          kPoseTolerance_m);
  }

  // The slider sets the time and moves the robot; step-forward goes one log row on.
  const json& slider = check["slider"];
  CHECK(std::abs(slider["t"].get<double>() - slider["expected_t"].get<double>()) < 1e-9);
  CHECK(std::abs(slider["pose_after"]["base_p_m"][0].get<double>() - slider["pose_before"]["base_p_m"][0].get<double>()) >
        0.01);
  CHECK(check["step"]["row_after"].get<int>() == check["step"]["row_before"].get<int>() + 1);
  CHECK(check["play_started"].get<bool>());
  // Each overlay a trot's log carries has a toggle that shows or hides it and changes the picture.
  for (const char* key : {"forces", "mpc", "contacts", "footholds", "swing"}) {
    INFO("overlay " << key);
    REQUIRE(check["toggles"].contains(key));
    const json& t = check["toggles"][key];
    CHECK(t["visible_after"].get<bool>() != t["visible_before"].get<bool>());
    CHECK(t["hash_after"] != t["hash_before"]);
    CHECK(t["restored"].get<bool>());
  }
  screenshot(out, "t=" + std::to_string(t_a), artifact("report_trot.png"), scratch);
}

TEST_CASE("report browser: a run that fell shows the fall in its timeline", "[report][browser]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_fall");
  const fs::path out = scratch / "out";
  // Joint gains far too weak to carry the robot: it sinks and falls within a second.
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/stand.yaml").string(), "--out", out.string(),
                       "--duration", "2", "--set", "stand.kp_Nm_per_rad=[5,5,5]", "--quiet"},
                      scratch) == 4);
  const std::string html = read_text(out / "report.html");
  CHECK(html.find("data-kind=\"fall\"") != std::string::npos);
  const std::string dom = dump_dom(out, "", scratch);
  const json check = self_check(dom);
  INFO("self-check: " << check.dump());
  REQUIRE(check.value("ready", false));
  CHECK(check["errors"].empty());
  CHECK(check["canvas"]["covered_fraction"].get<double>() > kMinCoveredFraction);
  // The timeline's fall: a table row and a mark the page placed on the strip under the slider.
  CHECK(dom.find("data-kind=\"fall\"") != std::string::npos);
  CHECK(dom.find("mark event-fall") != std::string::npos);
  CHECK(dom.find("The robot fell at t = ") != std::string::npos);
  screenshot(out, "", artifact("report_fall.png"), scratch);
}

// The position of needle in html; fails when it is absent.
std::size_t position(const std::string& html, const std::string& needle) {
  const std::size_t at = html.find(needle);
  INFO("looking for " << needle);
  REQUIRE(at != std::string::npos);
  return at;
}

TEST_CASE("report: the page opens with the verdict and the figures a run is judged by, then the summary by topic",
          "[report][layout]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_layout");
  const fs::path out = scratch / "out";
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/trot.yaml").string(), "--out", out.string(),
                       "--duration", "2", "--set", "locomotion.plots=false", "--quiet"},
                      scratch) == 0);
  const std::string html = read_text(out / "report.html");
  const json summary = json::parse(read_text(out / "summary.json"));
  // Verdict, its figures, then the replay, then the summary by topic.
  const std::size_t verdict = position(html, "<section id=\"verdict\">");
  const std::size_t figures = position(html, "<table class=\"key-figures\" id=\"key-figures\">");
  CHECK(verdict < figures);
  CHECK(figures < position(html, "id=\"replay-section\""));
  CHECK(position(html, "id=\"replay-section\"") < position(html, "id=\"summary-section\""));
  CHECK(std::regex_search(html, std::regex(R"(id="outcome">Walked 2 s without a fall, at -?[0-9.]+ m/s against [0-9.]+ m/s commanded\.</p>)")));
  // The figures a trot is judged by, each with numbers (a "?" would be a key the page did not find).
  const std::string table = html.substr(figures, html.find("</table>", figures) - figures);
  for (const char* label : {"forward velocity", "velocity tracking error", "yaw rate", "body height", "contacts",
                            "touchdown timing", "gait changes", "MPC", "largest tilt", "time"})
    CHECK_THAT(table, Catch::Contains("<tr><th>" + std::string(label) + "</th>"));
  CHECK_THAT(table, !Catch::Contains("?"));
  CHECK_THAT(table, Catch::Contains("s CPU"));
  // Every key of summary.json once, in a group by topic, the groups in the reader's order; none left to "Other".
  std::size_t rows = 0;
  for (const auto& [key, value] : summary.items()) {
    INFO("key " << key);
    const std::string row = "<tr data-key=\"" + key + "\">";
    const std::size_t at = html.find(row);
    CHECK(at != std::string::npos);
    CHECK(html.find(row, at + 1) == std::string::npos);
    ++rows;
  }
  CHECK(rows == summary.size());
  CHECK(html.find("id=\"summary-other\"") == std::string::npos);
  std::size_t last = 0;
  for (const char* group : {"outcome", "tracking", "body", "contacts", "mpc", "estimation", "actuation", "timing", "run"}) {
    const std::size_t at = position(html, std::string("id=\"summary-") + group + "\"");
    CHECK(at > last);
    last = at;
  }
  CHECK(html.find("<tr data-key=\"vx_mean_mps\">", position(html, "id=\"summary-tracking\"")) < position(html, "id=\"summary-body\""));
  CHECK(html.find("<tr data-key=\"mpc_solve_ms_p99\">", position(html, "id=\"summary-mpc\"")) < position(html, "id=\"summary-estimation\""));

  // A fall: the verdict says when and why (the bound the base crossed).
  const fs::path fell = scratch / "fell";
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/stand.yaml").string(), "--out", fell.string(),
                       "--duration", "0.2", "--set", "evaluation.min_base_height_m=1.0", "--quiet"},
                      scratch) == 4);
  CHECK(std::regex_search(read_text(fell / "report.html"),
                          std::regex(R"(id="outcome">The robot fell at t = [0-9.e-]+ s: the base came lower than )"
                                     R"(evaluation\.min_base_height_m 1 m above the ground\.</p>)")));
}

TEST_CASE("report: quadsim report rebuilds a run's page, and a directory that is not a run's is exit 2 with one line",
          "[report]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_cli");
  const fs::path out = scratch / "out";
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/stand.yaml").string(), "--out", out.string(),
                       "--duration", "0.3", "--quiet"},
                      scratch) == 0);
  fs::remove(out / "report.html");
  fs::remove_all(out / "report");
  REQUIRE(run_quadsim({"report", out.string()}, scratch) == 0);
  CHECK(fs::is_regular_file(out / "report.html"));
  CHECK(fs::is_regular_file(out / "report/scene.js"));

  const fs::path empty = scratch / "empty";
  fs::create_directories(empty);
  QuadsimProcess p({"report", empty.string()}, scratch);
  const int status = p.wait();
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  const std::string err = p.err();
  INFO("stderr: " << err);
  CHECK(quadsim::test::line_count(err) == 1);
  CHECK(err.find("not a finished run's out directory") != std::string::npos);
  CHECK_FALSE(fs::exists(empty / "report.html"));
}

TEST_CASE("report browser: a mesh robot on rough ground with a push: meshes, terrain, push arrow and event",
          "[report][browser]") {
  // The PyBullet Laikago: OBJ meshes and fixed joints, so the page's FK and mesh export are both exercised.
  quadsim::test::require_shared("robots/laikago-pybullet/laikago_toes_zup.urdf");
  const fs::path scratch = quadsim::test::scratch_dir("report_mesh_push");
  const fs::path out = scratch / "out";
  constexpr double kPushAt_s = 1.6;
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/trot.yaml").string(), "--out", out.string(),
                       "--duration", std::to_string(kTrotDuration_s), "--quiet",
                       "--set", "robot=" + (quadsim::test::source_dir() / "tests/data/laikago_pybullet.yaml").string(),
                       "--set", "terrain.type=heightfield", "--set", "terrain.amplitude_m=0.015",
                       "--set", "locomotion.pushes=[{t_s: 1.6, duration_s: 0.2, force_N: [0, 80, 0], point_B_m: [0, 0, 0]}]"},
                      scratch) == 0);
  const std::string scene = read_text(out / "report/scene.js");
  CHECK(scene.find("\"positions\"") != std::string::npos);       // mesh triangles
  CHECK(scene.find("\"type\":\"grid\"") != std::string::npos);   // terrain relief
  const std::string html = read_text(out / "report.html");
  CHECK(html.find("data-kind=\"push\"") != std::string::npos);

  const LogColumns log = read_log(out / "log.csv");
  const std::size_t row = swing_row(log, "FR", kPushAt_s + 0.05);
  char hash[96];
  std::snprintf(hash, sizeof hash, "t=%.10g&test=1", log.c.at("time_s")[row]);
  REQUIRE(log.c.at("time_s")[row] < kPushAt_s + 0.2);  // inside the push, so its arrow shows
  const json check = self_check(dump_dom(out, hash, scratch));
  INFO("self-check: " << check.dump());
  REQUIRE(check.value("ready", false));
  CHECK(check["errors"].empty());
  CHECK(check["canvas"]["covered_fraction"].get<double>() > kMinCoveredFraction);
  check_pose(check["poses"][0], log, row);
  REQUIRE(check["toggles"].contains("pushes"));
  CHECK(check["toggles"]["pushes"]["hash_after"] != check["toggles"]["pushes"]["hash_before"]);
  screenshot(out, hash, artifact("report_mesh_push_rough.png"), scratch);
}

TEST_CASE("report browser: a sweep's page lists its points, sorts, filters and links each point's report",
          "[report][sweep]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_sweep");
  const fs::path file = scratch / "gains.yaml";
  // Two stand gains (one falls at once) x two seeds: four short points.
  quadsim::test::write_text(file, "base: " + (quadsim::test::source_dir() / "configs/stand.yaml").string() +
                                      "\nset: [duration_s=1.5]\naxes: [{key: stand.kp_Nm_per_rad, values: [[0, 0, 0], [200, 200, 200]]}]\n"
                                      "seeds: 2\nmetrics: [base_height_mean_m, fell]\nsuccess: \"fell == false\"\nreport: true\n");
  const fs::path out = scratch / "out";
  REQUIRE(run_quadsim({"sweep", file.string(), "--out", out.string(), "--quiet"}, scratch) == 0);
  REQUIRE(fs::exists(out / "sweep_report.html"));
  const std::string page = "file://" + fs::absolute(out / "sweep_report.html").string();
  constexpr int kPoints = 4;
  {
    const json c = self_check(dump_dom_of(page, scratch));
    CHECK(c["errors"].empty());
    CHECK(c["rows_total"] == kPoints);
    CHECK(c["rows_shown"] == kPoints);
    CHECK(c["links"] == kPoints);  // every point has its own report.html
    CHECK(c["first_id"].get<std::string>().rfind("0000-", 0) == 0);
  }
  {
    const json c = self_check(dump_dom_of(page + "#status=failed", scratch));
    CHECK(c["rows_shown"] == 2);  // the two that fell
  }
  {
    const json c = self_check(dump_dom_of(page + "#filter=fell&sort=index&desc=1", scratch));
    CHECK(c["rows_shown"] == 2);
    CHECK(c["desc"] == true);
    CHECK(c["first_id"].get<std::string>().rfind("0001-", 0) == 0);  // the falling points are 0 and 1; descending
  }
  const fs::path artifacts = fs::path(QUADSIM_BINARY_DIR) / "artifacts";
  fs::create_directories(artifacts);
  const fs::path png = artifacts / "sweep_report.png";
  const quadsim::test::ChromiumResult r = quadsim::test::run_chromium(
      {"--window-size=1280,1100", "--virtual-time-budget=" + std::to_string(kVirtualTimeBudget_ms), "--screenshot=" + png.string()},
      page, scratch / "shot_stdout.txt", scratch / "shot_stderr.txt", scratch / "profile_shot", kChromiumDeadline_s);
  REQUIRE(r.exit_code == 0);
  CHECK(fs::file_size(png) > kMinScreenshotBytes);
  std::printf("sweep report screenshot: %s\n", png.c_str());
}

namespace {

// Markup that would show if a string reached a page unescaped: an element of class pwn, a handler and a
// script that mark the body, and the ends of every element a string is put in. No comma, slash-free
// variant for file names and log columns.
const std::string kHostile =
    "\"'><b class=pwn>b</b><img src=x onerror=\"document.body.dataset.pwned=1\"><script>document.body.dataset.pwned=1"
    "</script></pre></td></title><!--<script>";
const std::string kHostileName = "\"'><b class=pwn>&amp;";
std::string hostile(const std::string& field) { return field + ":" + kHostile; }

// Text as Chromium's --dump-dom writes a text node: & < > escaped, quotes as they are.
std::string html_escaped_text(const std::string& text) {
  std::string out;
  for (const char c : text) out += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : std::string(1, c);
  return out;
}

// The page's inline scripts: script elements without src (a JSON data block is not run and not counted).
int inline_scripts(const std::string& html) {
  const std::regex script(R"re(<script(\s[^>]*)?>)re", std::regex::icase);
  int n = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), script); it != std::sregex_iterator(); ++it) {
    const std::string attrs = (*it)[1].str();
    if (attrs.find("src=") == std::string::npos && attrs.find("type=\"application/json\"") == std::string::npos) ++n;
  }
  return n;
}

// Nothing hostile ran or became markup: no pwn element, no mark on the body, no planted image.
void check_inert(const std::string& dom) {
  CHECK(dom.find("class=\"pwn\"") == std::string::npos);
  CHECK(dom.find("data-pwned") == std::string::npos);
  CHECK(dom.find("<img src=\"x\"") == std::string::npos);
  CHECK(dom.find("href=\"javascript:") == std::string::npos);
}

fs::path first_png(const fs::path& dir) {
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".png") return e.path();
  FAIL("no PNG in " << dir);
  return {};
}

}  // namespace

TEST_CASE("report browser: hostile strings from the summary, config, log header and file names show as text and never run",
          "[report][browser][security]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_hostile");
  const fs::path out = scratch / "out";
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/trot.yaml").string(), "--out", out.string(),
                       "--duration", "0.6", "--quiet"},
                      scratch) == 0);
  // Every string of the summary the page shows: the title's, the outcome's events, gait changes, a segment's
  // command, a key and value of the table, a nested table and an array of objects.
  json s = json::parse(read_text(out / "summary.json"));
  s["config_path"] = "/runs/" + hostile("config_path");
  s["git_revision"] = hostile("git_revision");
  s["diverged"] = true;
  s["diverged_at_s"] = 0.2;
  s["diverged_where"] = hostile("diverged_where");
  s["interrupted"] = true;
  s["interrupted_at_s"] = 0.3;
  s["signal"] = hostile("signal");
  s["gait_changes"] = json::array({{{"gait", hostile("gait")}, {"requested_at_s", 0.1}, {"in_effect_from_s", 0.15}},
                                   {{"gait", hostile("gait_pending")}, {"requested_at_s", 0.5}, {"in_effect_from_s", nullptr}}});
  REQUIRE(!s["segments"].empty());
  s["segments"][0]["command"]["gait"] = hostile("segment_gait");
  s[hostile("key")] = hostile("value");
  s["nested"] = {{hostile("nested_key"), hostile("nested_value")}};
  s["rows"] = json::array({{{hostile("row_key"), hostile("row_value")}}});
  quadsim::test::write_text(out / "summary.json", s.dump(2));
  // The config as shown (a comment line survives in the page's <pre>).
  quadsim::test::write_text(out / "config.resolved.yaml", "# " + hostile("config") + "\n" + read_text(out / "config.resolved.yaml"));
  // Two log columns: one the page lists nowhere, one the replay loads (a leg's "_m" channel, into log.js).
  {
    std::istringstream in(read_text(out / "log.csv"));
    std::string line, log;
    std::getline(in, line);
    log = line + "," + kHostileName + ",FR_" + kHostileName + "_m\n";
    while (std::getline(in, line)) log += line + ",0,0\n";
    quadsim::test::write_text(out / "log.csv", log);
  }
  // A plot whose name is markup, and one named like a javascript: URL.
  const fs::path png = first_png(out);
  fs::copy_file(png, out / (kHostileName + ".png"));
  fs::copy_file(png, out / "javascript:document.body.dataset.pwned=1;x.png");
  fs::remove(out / "report.html");
  REQUIRE(run_quadsim({"report", out.string()}, scratch) == 0);

  const std::string html = read_text(out / "report.html");
  CHECK(inline_scripts(html) == 0);
  CHECK_THAT(html, Catch::Contains("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'self';"));
  CHECK_THAT(html, Catch::Contains("href=\"./javascript%3Adocument.body.dataset.pwned%3D1%3Bx.png\""));
  const std::string dom = dump_dom(out, "test=1", scratch);
  const json check = self_check(dom);
  INFO("self-check: " << check.dump());
  REQUIRE(check.value("ready", false));
  CHECK(check["errors"].empty());
  check_inert(dom);
  // Shown as text: each field's payload, escaped once, in the page the browser built.
  for (const char* field : {"config_path", "git_revision", "diverged_where", "signal", "gait", "gait_pending", "segment_gait",
                            "key", "value", "nested_key", "nested_value", "row_key", "row_value", "config"}) {
    INFO("field " << field);
    CHECK(dom.find(html_escaped_text(hostile(field))) != std::string::npos);
  }
}

TEST_CASE("report browser: the page's Content-Security-Policy stops an inline script planted in report.html",
          "[report][browser][security]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_csp");
  const fs::path out = scratch / "out";
  REQUIRE(run_quadsim({"run", (quadsim::test::source_dir() / "configs/stand.yaml").string(), "--out", out.string(),
                       "--duration", "0.3", "--quiet"},
                      scratch) == 0);
  // What an escaping bug would let through: an inline script and an inline handler.
  std::string html = read_text(out / "report.html");
  const std::size_t body_end = html.rfind("</body>");
  REQUIRE(body_end != std::string::npos);
  html.insert(body_end, "<script>document.body.dataset.pwned=1</script><img src=x onerror=\"document.body.dataset.pwned=1\">\n");
  quadsim::test::write_text(out / "report.html", html);
  const std::string dom = dump_dom(out, "", scratch);
  const json check = self_check(dom);
  INFO("self-check: " << check.dump());
  CHECK(dom.find("data-pwned") == std::string::npos);
  // The page itself saw the policy at work, and says so in its self-check.
  bool blocked = false;
  for (const json& e : check["errors"]) blocked = blocked || e.get<std::string>().find("Content-Security-Policy blocked") == 0;
  CHECK(blocked);
}

TEST_CASE("report browser: hostile names in every field of a sweep show as text in sweep_report.html and never run",
          "[report][sweep][browser][security]") {
  const fs::path scratch = quadsim::test::scratch_dir("report_sweep_hostile");
  const fs::path out = scratch / "out";
  const std::string axis = hostile("axis"), metric = hostile("metric"), id = "0000-" + kHostileName;
  json point = {{"index", 0}, {"id", id}, {"values", {{axis, hostile("axis_value")}}}, {"seed", 1},
                {"status", hostile("status")}, {"exit_code", 0}, {"success", true}, {"wall_s", 1.5},
                {"slurm_job_id", hostile("slurm_job_id")}, {"slurm_array_task_id", hostile("slurm_task")},
                {"metrics", {{metric, hostile("metric_value")}, {"fell", false}}}, {"reason", hostile("reason")}};
  const json sweep = {{"sweep_file", "/sweeps/" + kHostileName + ".yaml"}, {"base", hostile("base")},
                      {"planned_by", hostile("planned_by")}, {"aggregated_by", hostile("aggregated_by")},
                      {"axes", json::array({axis})}, {"metrics", json::array({metric, "fell"})},
                      {"success_criterion", hostile("success")}, {"plot_metric", metric},
                      {"counts", {{"points", 1}, {"done", 1}, {"exit_ok", 1}, {"failed", 0}, {"succeeded", 1}, {"not_done", 0}}},
                      {"points", json::array({point})}};
  // The point's own page, so its id is a link; a plot whose name is markup.
  fs::create_directories(out / "points" / id);
  quadsim::test::write_text(out / "points" / id / "report.html", "<!DOCTYPE html><title>point</title>\n");
  fs::copy_file(first_png(quadsim::test::source_dir() / "docs/figures/sweeps"), out / ("sweep_" + kHostileName + ".png"));
  quadsim::app::write_sweep_report(out, sweep);

  const std::string html = read_text(out / "sweep_report.html");
  CHECK(inline_scripts(html) == 0);
  CHECK_THAT(html, Catch::Contains("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'self';"));
  const std::string dom = dump_dom_of("file://" + fs::absolute(out / "sweep_report.html").string(), scratch);
  const json check = self_check(dom);
  INFO("self-check: " << check.dump());
  REQUIRE(check.value("ready", false));
  CHECK(check["errors"].empty());
  CHECK(check["rows_total"] == 1);
  CHECK(check["links"] == 1);
  CHECK(check["first_id"] == id);
  check_inert(dom);
  // The headings are the names themselves, as text.
  const std::vector<std::string> headings = check["headings"].get<std::vector<std::string>>();
  CHECK(std::find(headings.begin(), headings.end(), axis) != headings.end());
  CHECK(std::find(headings.begin(), headings.end(), metric) != headings.end());
  for (const char* field : {"base", "planned_by", "success", "axis_value", "status", "metric_value", "reason"}) {
    INFO("field " << field);
    CHECK(dom.find(html_escaped_text(hostile(field))) != std::string::npos);
  }
}
