// The gait files of a locomotion scenario (locomotion.gaits) and of set_command.
#include <algorithm>

#include "app/config/config_io.h"
#include "app/config/locomotion_config.h"
#include "core/input_error.h"

namespace quadsim::app {
namespace {

// A gait file that is not there: the key, the path and the gait files beside it and in the
// scenario's gaits/ folder (paths relative to the scenario, as it would name them).
InputError missing_gait(const std::filesystem::path& gait, const std::string& file, const std::string& key) {
  namespace fs = std::filesystem;
  const fs::path config_dir = fs::absolute(file).parent_path();
  std::vector<std::string> names, stems;
  std::string suggestion;
  for (const fs::path& dir : {gait.parent_path(), config_dir / "gaits"}) {
    if (dir == config_dir) continue;  // the scenarios' own folder: its files are scenarios, not gaits
    std::error_code ec;
    std::vector<fs::path> found;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".yaml") found.push_back(e.path());
    std::sort(found.begin(), found.end());
    for (const fs::path& p : found) {
      const std::string shown = p.lexically_relative(config_dir).string();
      if (std::find(names.begin(), names.end(), shown) != names.end()) continue;
      names.push_back(shown);
      stems.push_back(p.stem().string());
      if (suggestion.empty() && p.stem() == gait.stem()) suggestion = " (did you mean '" + shown + "'?)";
    }
  }
  if (suggestion.empty()) {
    const std::string close = config::closest_name(gait.stem().string(), stems);
    for (std::size_t i = 0; i < stems.size() && !close.empty(); ++i)
      if (close == stems[i]) suggestion = " (did you mean '" + names[i] + "'?)";
  }
  std::string listed;
  for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
  return input_error(file, key, "file '" + gait.lexically_relative(config_dir).string() + "' not found" + suggestion +
                                    "; expected a gait YAML, relative to " + file +
                                    (listed.empty() ? std::string() : ": one of " + listed));
}

}  // namespace

std::vector<GaitChange> load_gaits(const LocomotionConfig& lc, const std::string& file) {
  if (lc.gaits.empty() || lc.gaits.front().t_s != 0.0)
    throw input_error(file, "locomotion.gaits", "expected a list whose first entry has t_s 0");
  std::vector<GaitChange> changes;
  for (std::size_t i = 0; i < lc.gaits.size(); ++i) {
    const GaitSegment& g = lc.gaits[i];
    std::error_code ec;
    if (!std::filesystem::is_regular_file(g.gait.path, ec))
      throw missing_gait(g.gait.path, file, "locomotion.gaits[" + std::to_string(i) + "].gait");
    changes.push_back({g.t_s, load_gait(g.gait.path)});
  }
  for (std::size_t i = 1; i < changes.size(); ++i)
    if (!(changes[i].t_s > changes[i - 1].t_s))
      throw input_error(file, "locomotion.gaits[" + std::to_string(i) + "].t_s", "expected increasing times");
  for (std::size_t i = 1; i < lc.commands.size(); ++i)
    if (!(lc.commands[i].t_s > lc.commands[i - 1].t_s))
      throw input_error(file, "locomotion.commands[" + std::to_string(i) + "].t_s", "expected increasing times");
  return changes;
}

Gait load_gait(const std::filesystem::path& file) {
  GaitFile gf;
  config::ConfigReader::read_file(file, gf, config::load_yaml(file));
  const std::string f = file.string();
  auto check4 = [&](std::size_t n, const char* key) {
    if (n != kNumLegs) throw input_error(f, key, "has " + std::to_string(n) + " entries; expected 4 (FR, FL, RR, RL)");
  };
  check4(gf.duty_factor.size(), "duty_factor");
  check4(gf.initial_phase.size(), "initial_phase");
  check4(gf.initial_state.size(), "initial_state");
  Gait g;
  g.name = file.stem().string();
  g.stance_duration_s = gf.stance_duration_s;
  for (Leg leg : kAllLegs) {
    const std::size_t i = index(leg);
    g.duty_factor[i] = gf.duty_factor[i];
    g.initial_phase[i] = gf.initial_phase[i];
    const std::string& s = gf.initial_state[i];
    if (s != "swing" && s != "stance")
      throw input_error(f, "initial_state[" + std::to_string(i) + "]", "value '" + s + "', expected swing or stance");
    g.initial_state[i] = s == "swing" ? LegPhase::kSwing : LegPhase::kStance;
  }
  if (!next_all_stance(g, 0.0, 0.0))
    throw input_error(f, "duty_factor", "no instant has all four legs in stance; gait changes need one");
  return g;
}

}  // namespace quadsim::app
