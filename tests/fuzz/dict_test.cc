// The fuzz dictionaries (tests/fuzz/<harness>.dict) hold every key the
// schemas know: a key missing there is one the fuzzer must find byte by byte.
//
// Scenario keys come from the schema itself: config::to_yaml of the default
// RunConfig (every struct field, defaults included) and of every shipped
// config (so that the fields of list items such as commands, gaits and pushes
// appear). A new key (the terrain's slope, stairs, ramp, ...) fails this test
// until its `"key: "` line is added to scenario.dict; a key only inside a list
// item is seen once a shipped config uses that list.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "app/config/config_io.h"
#include "app/config/locomotion_config.h"
#include "app/config/run_config.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

void collect_keys(const YAML::Node& node, std::set<std::string>& keys) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      keys.insert(kv.first.as<std::string>());
      collect_keys(kv.second, keys);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) collect_keys(item, keys);
  }
}

std::set<std::string> dictionary_entries(const std::filesystem::path& dict) {
  std::ifstream in(dict);
  std::set<std::string> entries;
  for (std::string line; std::getline(in, line);) {
    const auto open = line.find('"');
    const auto close = line.rfind('"');
    if (open != std::string::npos && close > open) entries.insert(line.substr(open + 1, close - open - 1));
  }
  return entries;
}

std::vector<std::filesystem::path> yaml_files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

// Every key's `"key: "` entry, or the list of those missing.
std::vector<std::string> missing(const std::set<std::string>& keys, const std::filesystem::path& dict) {
  const std::set<std::string> entries = dictionary_entries(dict);
  std::vector<std::string> out;
  for (const std::string& k : keys)
    if (!entries.count(k + ": ")) out.push_back(k);
  return out;
}

}  // namespace

TEST_CASE("scenario.dict holds every scenario key the schema knows", "[fuzz][dict]") {
  std::set<std::string> keys;
  collect_keys(YAML::Load(config::to_yaml(app::RunConfig{})), keys);
  for (const auto& file : yaml_files(test::source_dir() / "configs"))
    collect_keys(YAML::Load(config::to_yaml(app::load_run_config(file))), keys);
  // The video overlay's keys, named by issue 13: the schema must still have them.
  CHECK(keys.count("pushes"));
  CHECK(keys.count("push_scale_m_per_N"));
  const auto absent = missing(keys, test::source_dir() / "tests/fuzz/scenario.dict");
  INFO("add to tests/fuzz/scenario.dict, one line each as \"key: \"");
  CHECK(absent == std::vector<std::string>{});
}

TEST_CASE("gait.dict and robot.dict hold every key of the gait and robot schemas", "[fuzz][dict]") {
  std::set<std::string> gait_keys;
  collect_keys(YAML::Load(config::to_yaml(app::GaitFile{})), gait_keys);
  for (const auto& file : yaml_files(test::source_dir() / "configs/gaits")) collect_keys(YAML::LoadFile(file.string()), gait_keys);
  CHECK(missing(gait_keys, test::source_dir() / "tests/fuzz/gait.dict") == std::vector<std::string>{});
  std::set<std::string> robot_keys;
  for (const auto& dir : std::filesystem::directory_iterator(test::source_dir() / "robots"))
    if (dir.is_directory())
      for (const auto& file : yaml_files(dir.path())) collect_keys(YAML::LoadFile(file.string()), robot_keys);
  CHECK(missing(robot_keys, test::source_dir() / "tests/fuzz/robot.dict") == std::vector<std::string>{});
}
