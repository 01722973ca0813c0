// What the command line says (issue 24.4): a run's one closing line and --json,
// each command's own --help with exit codes that are the code's, and floats in
// config.resolved.yaml in their shortest round-trip form. Through the real binary.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/config/config_io.h"
#include "app/config/run_config.h"
#include "quadsim_process.h"
#include "test_paths.h"

namespace {

using quadsim::test::QuadsimProcess;
namespace fs = std::filesystem;

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitFell = 4;

const std::string kStand = (quadsim::test::source_dir() / "configs/stand.yaml").string();

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

Outcome run_quadsim(const std::vector<std::string>& args, const fs::path& capture) {
  QuadsimProcess p(args, capture);
  REQUIRE(p.started());
  const int status = p.wait();
  REQUIRE(WIFEXITED(status));
  return {WEXITSTATUS(status), p.out(), p.err()};
}

// The "Exit codes:" paragraph of a help text as code -> its words ("128" for "128 + signal").
std::map<int, std::string> exit_code_words(const std::string& help) {
  const auto at = help.find("Exit codes:");
  REQUIRE(at != std::string::npos);
  std::string block = help.substr(at + std::string("Exit codes:").size());
  block = std::regex_replace(block, std::regex(R"(\s+)"), " ");
  const std::regex code(R"((?:^ |, )(\d+) )");
  std::map<int, std::string> words;
  std::vector<std::pair<int, std::size_t>> starts;
  for (auto it = std::sregex_iterator(block.begin(), block.end(), code); it != std::sregex_iterator(); ++it)
    starts.emplace_back(std::stoi((*it)[1]), static_cast<std::size_t>(it->position() + it->length()));
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const std::size_t end = i + 1 < starts.size() ? block.rfind(", ", starts[i + 1].second - 1) : block.size();
    words[starts[i].first] = block.substr(starts[i].second, end - starts[i].second);
  }
  return words;
}

}  // namespace

TEST_CASE("quadsim run ends with one line naming report.html and its exit code; --json prints summary.json", "[cli][words]") {
  const fs::path dir = quadsim::test::scratch_dir("cli_words_run");
  const fs::path ok = dir / "ok";
  const Outcome stood = run_quadsim({"run", kStand, "--out", ok.string(), "--duration", "0.5"}, dir);
  INFO("stdout: " << stood.out << "\nstderr: " << stood.err);
  REQUIRE(stood.exit_code == kExitOk);
  CHECK(stood.out == "quadsim: stood 0.5 s, report " + (ok / "report.html").string() + " (exit 0)\n");

  // The base starts at 0.48 m, below this bound: fallen at once; the line says so, and the code.
  const fs::path fell = dir / "fell";
  const Outcome fall = run_quadsim({"run", kStand, "--out", fell.string(), "--quiet", "--duration", "0.2", "--set",
                                    "evaluation.min_base_height_m=1.0"},
                                   dir);
  INFO("stdout: " << fall.out);
  REQUIRE(fall.exit_code == kExitFell);
  CHECK(std::regex_match(fall.out, std::regex(R"(quadsim: fell at t = \d\.\d{3} s, report .*/fell/report\.html \(exit 4\)\n)")));

  // --json: stdout is summary.json's text and nothing else; the line goes to stderr (not with --quiet).
  const fs::path json_dir = dir / "json";
  const Outcome js = run_quadsim({"run", kStand, "--out", json_dir.string(), "--duration", "0.5", "--json"}, dir);
  REQUIRE(js.exit_code == kExitOk);
  const nlohmann::json printed = nlohmann::json::parse(js.out);
  CHECK(printed == nlohmann::json::parse(quadsim::test::read_text(json_dir / "summary.json")));
  CHECK_THAT(js.err, Catch::EndsWith("quadsim: stood 0.5 s, report " + (json_dir / "report.html").string() + " (exit 0)\n"));
  const Outcome quiet_js = run_quadsim({"run", kStand, "--out", json_dir.string(), "--duration", "0.5", "--json", "--quiet"}, dir);
  REQUIRE(quiet_js.exit_code == kExitOk);
  CHECK(nlohmann::json::parse(quiet_js.out).value("steps", 0) == 500);
  CHECK(quiet_js.err.empty());
}

TEST_CASE("each command's --help is its own, and shows a required config as required", "[cli][words][help]") {
  const fs::path dir = quadsim::test::scratch_dir("cli_words_help");
  const Outcome top = run_quadsim({"--help"}, dir);
  REQUIRE(top.exit_code == kExitOk);
  std::set<std::string> seen = {top.out};
  // A line only one command's help has: the top level's examples are not repeated below it.
  const std::map<std::string, std::string> own = {
      {"run", "quadsim run configs/trot.yaml --video trot.mp4"},
      {"validate", "quadsim validate configs/trot.yaml --set"},
      {"render-figures", "quadsim render-figures configs/stand.yaml --times 0 0.2 0.4 1"},
      {"bench", "quadsim bench soak"},
      {"sweep", "quadsim sweep configs/sweeps/terrain.yaml --dry-run"},
      {"report", "rebuild a run's report.html (its path on stdout)"},
      {"schema", "quadsim schema cli > docs/reference/cli.md"},
  };
  for (const auto& [command, line] : own) {
    INFO("quadsim " << command << " --help");
    const Outcome help = run_quadsim({command, "--help"}, dir);
    CHECK(help.exit_code == kExitOk);
    CHECK(seen.insert(help.out).second);  // no two commands share a help text
    CHECK_THAT(help.out, Catch::Contains(line));
    CHECK_THAT(help.out, Catch::Contains("Exit codes:"));
    for (const auto& [other, other_line] : own)
      if (other != command) CHECK_THAT(help.out, !Catch::Contains(other_line));
    CHECK_THAT(top.out, !Catch::Contains(line));
  }
  // run, validate and render-figures need their config: no brackets around it in the usage line.
  for (const char* command : {"run", "validate", "render-figures"}) {
    INFO("quadsim " << command << " --help");
    const Outcome help = run_quadsim({command, "--help"}, dir);
    CHECK(std::regex_search(help.out, std::regex(std::string(R"(Usage: \S*quadsim )") + command + R"( \[OPTIONS\] config\n)")));
    CHECK_THAT(help.out, Catch::Contains("REQUIRED"));
  }
}

TEST_CASE("the exit codes in --help are the code's: a symbolic link in --out is exit 2, not 6", "[cli][words][exit-codes]") {
  const fs::path dir = quadsim::test::scratch_dir("cli_words_exit_codes");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  fs::create_symlink(dir / "elsewhere.csv", out / "log.csv");
  const Outcome linked = run_quadsim({"run", kStand, "--out", out.string(), "--quiet", "--duration", "0.1"}, dir);
  REQUIRE(linked.exit_code == kExitBadInput);
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"}, std::vector<std::string>{"run", "--help"}}) {
    const Outcome help = run_quadsim(args, dir);
    INFO(help.out);
    const std::map<int, std::string> words = exit_code_words(help.out);
    REQUIRE(words.count(kExitBadInput) == 1);
    REQUIRE(words.count(6) == 1);
    CHECK_THAT(words.at(kExitBadInput), Catch::Contains("symbolic link"));
    CHECK_THAT(words.at(6), !Catch::Contains("symbolic link in --out"));
  }
  // Every code of the top level's list is one the guide's table has, and the other way round.
  const std::map<int, std::string> top = exit_code_words(run_quadsim({"--help"}, dir).out);
  std::set<int> listed;
  for (const auto& [code, text] : top) listed.insert(code);
  CHECK(listed == std::set<int>{0, 2, 3, 4, 5, 6, 7, 128, 70});
}

TEST_CASE("config.resolved.yaml writes each float in its shortest round-trip form", "[cli][words][yaml]") {
  using namespace quadsim;
  const fs::path dir = test::scratch_dir("cli_words_yaml");
  // 0.3 typed in; 0.1 + 0.2 is another double, whose shortest form has 17 digits.
  const Outcome r = run_quadsim({"run", kStand, "--out", (dir / "out").string(), "--quiet", "--duration", "0.1", "--set",
                                 "evaluation.max_tilt_rad=0.3", "--set", "evaluation.min_base_height_m=0.30000000000000004"},
                                dir);
  REQUIRE(r.exit_code == kExitOk);
  const std::string yaml = test::read_text(dir / "out" / "config.resolved.yaml");
  INFO(yaml);
  CHECK_THAT(yaml, Catch::Contains("max_tilt_rad: 0.3\n"));
  CHECK_THAT(yaml, Catch::Contains("min_base_height_m: 0.30000000000000004\n"));
  // Every number in the file is the shortest text that reads back as the same double.
  const std::regex number(R"((?:: |\[|, )(-?\d[\d.e+-]*)(?=[,\]\n]))");
  int numbers = 0;
  for (auto it = std::sregex_iterator(yaml.begin(), yaml.end(), number); it != std::sregex_iterator(); ++it, ++numbers) {
    const std::string text = (*it)[1];
    INFO("number " << text);
    CHECK(config::number_text(std::stod(text)) == text);
  }
  CHECK(numbers > 50);
  // And the file reads back to the same config, written the same.
  const app::RunConfig again = app::load_run_config(dir / "out" / "config.resolved.yaml");
  CHECK(yaml.substr(yaml.find('\n') + 1) == config::to_yaml(again));
  CHECK(config::yaml_number(INFINITY) == ".inf");
  CHECK(config::yaml_number(-INFINITY) == "-.inf");
  CHECK(config::yaml_number(NAN) == ".nan");
}
