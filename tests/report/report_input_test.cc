// `quadsim report OUT_DIR` on what a finished run left, edited: a key of
// summary.json of the wrong type, a log.csv row that is not one number per
// column, a wrong value in config.resolved.yaml are bad input (exit 2, one
// line naming the file, the key or row and column, the value and what was
// expected; nothing written), never an internal error or a replay with rows
// silently missing.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "quadsim_process.h"
#include "test_paths.h"

namespace fs = std::filesystem;
using nlohmann::json;
using quadsim::test::QuadsimProcess;
using quadsim::test::read_text;
using quadsim::test::write_text;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
// A 2 s stand logs 200 rows at 100 Hz: the log, with a bad cell in row 5.
constexpr const char* kStandDuration_s = "2";
constexpr std::size_t kStandRows = 200;

struct Outcome {
  int exit_code = -1;
  std::string err;
};

Outcome quadsim_cli(const std::vector<std::string>& args, const fs::path& capture) {
  QuadsimProcess p(args, capture);
  REQUIRE(p.started());
  const int status = p.wait();
  REQUIRE(WIFEXITED(status));
  return {WEXITSTATUS(status), p.err()};
}

// One real stand run per test case (ctest runs the cases side by side, each its own process), made once
// for its sections; each section edits its own copy without the report.
const fs::path& finished_run(const std::string& test_case) {
  static std::map<std::string, fs::path> runs;
  if (const auto it = runs.find(test_case); it != runs.end()) return it->second;
  const fs::path scratch = quadsim::test::scratch_dir("report_input_run_" + test_case);
  const fs::path dir = scratch / "out";
  const Outcome r = quadsim_cli({"run", (quadsim::test::source_dir() / "configs/stand.yaml").string(), "--out", dir.string(),
                                 "--duration", kStandDuration_s, "--quiet"},
                                scratch);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == kExitOk);
  return runs.emplace(test_case, dir).first->second;
}

fs::path copy_without_report(const std::string& test_case, const std::string& name) {
  const fs::path dir = quadsim::test::scratch_dir("report_input_" + test_case + "_" + name) / "out";
  fs::copy(finished_run(test_case), dir, fs::copy_options::recursive);
  fs::remove(dir / "report.html");
  fs::remove_all(dir / "report");
  fs::remove(dir / ".quadsim.lock");
  return dir;
}

// `quadsim report dir` is exit 2 with one line holding every piece of expected; nothing written.
void check_refused(const fs::path& dir, const std::vector<std::string>& expected) {
  const Outcome r = quadsim_cli({"report", dir.string()}, dir.parent_path());
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == kExitBadInput);
  CHECK(quadsim::test::line_count(r.err) == 1);
  for (const std::string& piece : expected) CHECK_THAT(r.err, Catch::Contains(piece));
  CHECK_FALSE(fs::exists(dir / "report.html"));
  CHECK_FALSE(fs::exists(dir / "report"));
}

json summary_of(const fs::path& dir) { return json::parse(read_text(dir / "summary.json")); }
void write_summary(const fs::path& dir, const json& s) { write_text(dir / "summary.json", s.dump(2) + "\n"); }

// log.csv's lines (the header first), and back.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}
std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

// The i-th cell (0-based) of a CSV line replaced.
std::string with_cell(const std::string& line, std::size_t i, const std::string& cell) {
  std::size_t begin = 0;
  for (std::size_t k = 0; k < i; ++k) begin = line.find(',', begin) + 1;
  const std::size_t end = std::min(line.find(',', begin), line.size());
  return line.substr(0, begin) + cell + line.substr(end);
}

}  // namespace

TEST_CASE("quadsim report: a summary.json key of the wrong type is exit 2 naming the file, key, value and type",
          "[report][input]") {
  struct Case {
    const char* name;
    std::function<void(json&)> edit;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      {"fell_string", [](json& s) { s["fell"] = "yes"; }, {"summary.json", "fell", "\"yes\"", "expected true or false"}},
      {"array_at_top", [](json& s) { s = json::array({1, 2}); }, {"summary.json", "top level", "[1,2]", "expected an object"}},
      {"diverged_number", [](json& s) { s["diverged"] = 1; }, {"summary.json", "diverged", "value 1", "expected true or false"}},
      {"config_path_number", [](json& s) { s["config_path"] = 7; }, {"summary.json", "config_path", "value 7", "expected a string"}},
      {"settle_string", [](json& s) { s["segment_settle_s"] = "soon"; },
       {"summary.json", "segment_settle_s", "\"soon\"", "expected a number"}},
      {"contacts_string", [](json& s) { s["early_contacts"] = "many"; },
       {"summary.json", "early_contacts", "\"many\"", "expected an integer"}},
      {"segment_not_object", [](json& s) { s["segments"] = json::array({"first"}); },
       {"summary.json", "segments[0]", "\"first\"", "expected an object"}},
      {"segment_command_string", [](json& s) { s["segments"] = json::array({{{"command", "walk"}}}); },
       {"summary.json", "segments[0].command", "\"walk\"", "expected an object"}},
      {"gait_name_number", [](json& s) { s["gait_changes"] = json::array({{{"gait", 3}, {"requested_at_s", 0.0}}}); },
       {"summary.json", "gait_changes[0].gait", "value 3", "expected a string"}},
      {"signal_number", [](json& s) { s["interrupted"] = true; s["signal"] = 2; },
       {"summary.json", "signal", "value 2", "expected a string or null"}},
  };
  for (const Case& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const fs::path dir = copy_without_report("summary_types", c.name);
      json s = summary_of(dir);
      c.edit(s);
      write_summary(dir, s);
      check_refused(dir, c.expected);
    }
  }
}

TEST_CASE("quadsim report: a non-numeric cell in log.csv is exit 2 naming the row and column, never rows dropped",
          "[report][input]") {
  const fs::path dir = copy_without_report("log_cell", "row5");
  std::vector<std::string> lines = lines_of(read_text(dir / "log.csv"));
  REQUIRE(lines.size() == kStandRows + 1);
  // Row 5 (line 6), column 3 (base_y_m): the log, where the replay kept 4 of 200 rows.
  lines[5] = with_cell(lines[5], 2, "abc");
  write_text(dir / "log.csv", joined(lines));
  check_refused(dir, {"log.csv", "row 5 (line 6)", "column 3 (base_y_m)", "'abc'", "expected a number"});
}

TEST_CASE("quadsim report: a log.csv row with a cell missing or one too many is exit 2 naming the row",
          "[report][input]") {
  for (const bool missing : {true, false}) {
    DYNAMIC_SECTION((missing ? "missing" : "extra")) {
      const fs::path dir = copy_without_report("log_cells", missing ? "short_row" : "long_row");
      std::vector<std::string> lines = lines_of(read_text(dir / "log.csv"));
      const std::size_t header_columns = std::count(lines[0].begin(), lines[0].end(), ',') + 1;
      lines[100] = missing ? lines[100].substr(0, lines[100].rfind(',')) : lines[100] + ",1";
      write_text(dir / "log.csv", joined(lines));
      if (missing)
        check_refused(dir, {"log.csv", "row 100 (line 101)", std::to_string(header_columns - 1) + " cells",
                            "expected " + std::to_string(header_columns)});
      else
        check_refused(dir, {"log.csv", "row 100 (line 101)", "more cells than the header's " + std::to_string(header_columns)});
    }
  }
}

TEST_CASE("quadsim report: a last log.csv row cut short (no newline) is left out and said, and every whole row is replayed",
          "[report][input]") {
  const fs::path dir = copy_without_report("log_cut_short", "last_row");
  std::string log = read_text(dir / "log.csv");
  // A run killed mid-row: half of a last row, no newline.
  const std::vector<std::string> lines = lines_of(log);
  log += lines.back().substr(0, lines.back().size() / 2);
  write_text(dir / "log.csv", log);
  const Outcome r = quadsim_cli({"report", dir.string()}, dir.parent_path());
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == kExitOk);
  CHECK_THAT(read_text(dir / "report/log.js"), Catch::Contains("\"rows\": " + std::to_string(kStandRows)));
  CHECK_THAT(read_text(dir / "report.html"), Catch::Contains("row without its newline"));
}

TEST_CASE("quadsim report: a wrong value in config.resolved.yaml is exit 2 naming the file and key", "[report][input]") {
  const fs::path dir = copy_without_report("config_type", "seed");
  std::string yaml = read_text(dir / "config.resolved.yaml");
  const std::size_t at = yaml.find("\nseed: ");
  REQUIRE(at != std::string::npos);
  const std::size_t end = yaml.find('\n', at + 1);
  yaml = yaml.substr(0, at) + "\nseed: [1, 2]" + yaml.substr(end);
  write_text(dir / "config.resolved.yaml", yaml);
  check_refused(dir, {"config.resolved.yaml", "seed"});
}

TEST_CASE("quadsim report: a summary key the page only lists may hold any JSON, shown as it is", "[report][input]") {
  const fs::path dir = copy_without_report("any_json", "lists");
  json s = summary_of(dir);
  // An array of objects becomes a small table; one with a non-object in it is shown as its JSON.
  s["mixed_list"] = json::array({{{"a", 1}}, 5});
  s["strings"] = json::array({"x", "y"});
  write_summary(dir, s);
  const Outcome r = quadsim_cli({"report", dir.string()}, dir.parent_path());
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == kExitOk);
  const std::string html = read_text(dir / "report.html");
  CHECK_THAT(html, Catch::Contains("<tr data-key=\"mixed_list\"><th>mixed_list</th><td>[{&quot;a&quot;:1},5]</td></tr>"));
  CHECK_THAT(html, Catch::Contains("<tr data-key=\"strings\"><th>strings</th><td>[&quot;x&quot;,&quot;y&quot;]</td></tr>"));
  // Keys no topic names are listed under Other, not dropped.
  CHECK(html.find("id=\"summary-other\"") < html.find("<tr data-key=\"mixed_list\">"));
}
