// Replays the fuzz harnesses (harnesses.h) over the shipped seed files and every
// input a fuzzer once failed on (regressions/<harness>/), in an ordinary build:
// a harness that aborts or lets a non-input exception escape fails this test.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <vector>

#include "harnesses.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

using Harness = int (*)(const std::uint8_t*, std::size_t);

std::vector<std::filesystem::path> files_in(const std::filesystem::path& dir, const std::string& extension = "") {
  std::vector<std::filesystem::path> files;
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_regular_file() && (extension.empty() || e.path().extension() == extension)) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void replay(Harness harness, const std::string& input, const std::string& what) {
  INFO(what);
  CHECK(harness(reinterpret_cast<const std::uint8_t*>(input.data()), input.size()) == 0);
}

void replay_regressions(Harness harness, const std::string& name) {
  for (const auto& f : files_in(test::source_dir() / "tests/fuzz/regressions" / name)) replay(harness, read_text(f), f);
}

}  // namespace

TEST_CASE("fuzz scenario: shipped configs and regressions", "[fuzz]") {
  const auto seeds = files_in(test::source_dir() / "configs", ".yaml");
  REQUIRE(!seeds.empty());
  for (const auto& f : seeds) replay(fuzz::scenario, read_text(f), f);
  replay_regressions(fuzz::scenario, "scenario");
}

TEST_CASE("fuzz robot: shipped robots and regressions", "[fuzz]") {
  std::vector<std::filesystem::path> seeds;
  for (const auto& dir : std::filesystem::directory_iterator(test::source_dir() / "robots"))
    for (const auto& f : files_in(dir.path(), ".yaml")) seeds.push_back(f);
  REQUIRE(!seeds.empty());
  for (const auto& f : seeds) replay(fuzz::robot, fuzz::robot_input(f), f);
  replay_regressions(fuzz::robot, "robot");
}

TEST_CASE("fuzz gait: shipped gaits and regressions", "[fuzz]") {
  const auto seeds = files_in(test::source_dir() / "configs/gaits", ".yaml");
  REQUIRE(!seeds.empty());
  for (const auto& f : seeds) replay(fuzz::gait, read_text(f), f);
  replay_regressions(fuzz::gait, "gait");
}

TEST_CASE("fuzz criterion: seed criteria and regressions", "[fuzz]") {
  std::stringstream seeds(read_text(test::source_dir() / "tests/fuzz/criterion_seeds.txt"));
  int n = 0;
  for (std::string line; std::getline(seeds, line); ++n) replay(fuzz::criterion, line, "criterion seed: " + line);
  REQUIRE(n > 0);
  replay_regressions(fuzz::criterion, "criterion");
}
