// validate and run agree on every bad input (issue 11.2), and the exit codes
// are the guide's (docs/guides/running.md; issue 13.3): each case goes through the real quadsim
// binary, as `validate` and as `run --out <fresh dir>`, and must exit 2 with
// the same single line, writing nothing.
#include <catch2/catch.hpp>

#include <sched.h>
#include <sys/wait.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "quadsim_process.h"
#include "test_paths.h"




namespace quadsim {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitFell = 4;
constexpr int kExitVideoFailed = 5;
constexpr int kExitOutputFailed = 6;
constexpr int kExitSlurmFailed = 7;
constexpr int kExitSignalBase = 128;

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

struct Outcome {
  int exit_code = -1;
  std::string out, err;
};

// Runs quadsim with args (no shell), stdout and stderr captured in files under capture_dir.
Outcome run_quadsim(const std::vector<std::string>& args, const std::filesystem::path& capture_dir,
                    const std::vector<std::string>& env = {}) {
  test::QuadsimProcess p(args, capture_dir, {}, env);
  REQUIRE(p.started());
  const int status = p.wait();
  REQUIRE(WIFEXITED(status));
  return {WEXITSTATUS(status), p.out(), p.err()};
}

// Every path under dir, to see that a failed command wrote nothing.
std::set<std::string> tree(const std::filesystem::path& dir) {
  std::set<std::string> paths;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) paths.insert(e.path().string());
  return paths;
}

const std::string kSource = test::source_dir().string();
const std::string kLaikagoYaml = kSource + "/robots/laikago/laikago.yaml";
const std::string kLaikagoUrdf = kSource + "/robots/laikago/laikago.urdf";
const std::string kTrotGait = kSource + "/configs/gaits/trot.yaml";
const std::string kThesisLegUrdf = kSource + "/robots/thesis_leg/thesis_leg_isotropic.urdf";

// `text` with each `from` replaced once by `to`; fails if a `from` is absent.
std::string edited(std::string text, const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  return text;
}

// The Laikago robot YAML with edits, its URDF (or `urdf`) named by absolute path.
std::string laikago_robot(std::vector<std::pair<std::string, std::string>> edits, const std::string& urdf = kLaikagoUrdf) {
  edits.insert(edits.begin(), {"urdf: laikago.urdf", "urdf: " + urdf});
  return edited(read(kLaikagoYaml), edits);
}

std::string urdf_link(const std::string& name) {
  return "<link name='" + name + "'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' iyz='0' izz='1'/>"
         "</inertial></link>";
}

const std::string kLocomotion = "robot: " + kLaikagoYaml + "\nscenario: locomotion\nduration_s: 0.1\nlocomotion:\n";
const std::string kSwing = "scenario: swing_leg\nduration_s: 0.1\nswing_leg:\n  plots: false\n";
const std::string kStand = "robot: " + kLaikagoYaml + "\nduration_s: 0.1\n";

// One bad input: the files of its directory, the config (relative to it, or
// absolute), extra command-line arguments, and what its message must name.
struct BadInput {
  std::string name;
  std::vector<std::pair<std::string, std::string>> files;  // name, text
  std::string config = "run.yaml";
  std::vector<std::string> args;
  std::vector<std::string> expected;
};

// The bad inputs of the suite (tests/app/bad_input_test.cc, tests/swing/bad_input_test.cc,
// tests/sim/urdf_test.cc), issue 11's base_link case, and the command line's own.
std::vector<BadInput> bad_inputs() {
  const std::string neg_mass_urdf =
      edited(read(kLaikagoUrdf), {{"<mass value=\"1.527\"/>", "<mass value=\"-1.527\"/>"}});
  return {
      // tests/app/bad_input_test.cc
      {"missing config", {}, "/nonexistent/dir/nope.yaml", {}, {"/nonexistent/dir/nope.yaml", "not found"}},
      {"missing URDF", {{"robot.yaml", "urdf: missing.urdf\nbase_link: chassis\n"}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "urdf", "missing.urdf"}},
      {"malformed YAML", {{"run.yaml", "duration_s: 3\nphysics: [1, 2\n"}}, "run.yaml", {}, {"run.yaml", "malformed YAML", "line"}},
      {"unknown key", {{"run.yaml", kStand + "duraton_s: 3\n"}}, "run.yaml", {}, {"run.yaml", "duraton_s", "unknown key"}},
      {"unknown nested key", {{"run.yaml", kStand + "physics: {dt: 0.001}\n"}}, "run.yaml", {}, {"physics.dt", "dt_s"}},
      {"wrong type: number", {{"run.yaml", "robot: " + kLaikagoYaml + "\nduration_s: ten\n"}}, "run.yaml", {}, {"duration_s", "'ten'", "expected a number"}},
      {"wrong type: mapping", {{"run.yaml", kStand + "stand: 3\n"}}, "run.yaml", {}, {"stand", "expected a mapping"}},
      {"wrong type: bool", {{"run.yaml", kStand + "evaluation: {stop_on_fall: maybe}\n"}}, "run.yaml", {},
       {"evaluation.stop_on_fall", "true or false"}},
      {"dt 0", {{"run.yaml", kStand + "physics: {dt_s: 0}\n"}}, "run.yaml", {}, {"run.yaml", "physics.dt_s", "'0'", "[1e-05, 0.01]"}},
      {"dt negative", {{"run.yaml", kStand + "physics: {dt_s: -0.001}\n"}}, "run.yaml", {}, {"physics.dt_s", "'-0.001'"}},
      {"NaN gain", {{"run.yaml", kStand + "stand: {kp_Nm_per_rad: [.nan, 1, 1]}\n"}}, "run.yaml", {},
       {"stand.kp_Nm_per_rad[0]", "'.nan'", ">= 0"}},
      {"negative URDF mass",
       {{"neg.urdf", neg_mass_urdf}, {"robot.yaml", laikago_robot({}, "neg.urdf")}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"neg.urdf", "_upper_leg", "mass", "-1.527"}},
      {"robot joint the URDF lacks (stand)",
       {{"robot.yaml", laikago_robot({{"FL_knee", "FL_ankle"}})}, {"run.yaml", "robot: robot.yaml\nduration_s: 0.1\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.FL.joints[2]", "FL_ankle"}},
      {"URDF joint with a missing parent",
       {{"r.urdf", "<robot name='r'>" + urdf_link("a") + urdf_link("b") +
                       "<joint name='j' type='revolute'><parent link='ghost'/><child link='b'/>"
                       "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>"},
        {"robot.yaml", laikago_robot({}, "r.urdf")}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"r.urdf", "ghost"}},
      {"URDF with two roots",
       {{"r.urdf", "<robot name='r'>" + urdf_link("a") + urdf_link("b") + "</robot>"},
        {"robot.yaml", laikago_robot({}, "r.urdf")}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"r.urdf", "root"}},
      {"URDF not XML",
       {{"r.urdf", "this is not a robot"}, {"robot.yaml", laikago_robot({}, "r.urdf")}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"r.urdf"}},
      {"gait file missing", {{"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: nowhere.yaml}]\n"}}, "run.yaml", {},
       {"nowhere.yaml", "not found"}},
      {"gait with three duty factors",
       {{"three.yaml", "duty_factor: [0.6, 0.6, 0.6]\ninitial_phase: [0, 0, 0, 0]\ninitial_state: [stance, stance, stance, stance]\n"},
        {"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: three.yaml}]\n"}},
       "run.yaml", {}, {"three.yaml", "duty_factor", "expected 4"}},
      {"gait initial state flying",
       {{"flying.yaml", "duty_factor: [0.6, 0.6, 0.6, 0.6]\ninitial_phase: [0, 0, 0, 0]\n"
                        "initial_state: [stance, flying, stance, stance]\n"},
        {"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: flying.yaml}]\n"}},
       "run.yaml", {}, {"flying.yaml", "initial_state[1]", "'flying'"}},
      {"gait schedule not from 0", {{"run.yaml", kLocomotion + "  gaits: [{t_s: 1, gait: " + kTrotGait + "}]\n"}}, "run.yaml", {},
       {"locomotion.gaits", "t_s 0"}},
      {"command schedule backwards",
       {{"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: " + kTrotGait + "}]\n  commands: [{t_s: 2}, {t_s: 1}]\n"}},
       "run.yaml", {}, {"locomotion.commands[1].t_s", "increasing"}},
      {"terrain lava", {{"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: " + kTrotGait + "}]\nterrain: {type: lava}\n"}},
       "run.yaml", {}, {"terrain.type", "'lava'", "flat, heightfield, step"}},
      // tests/sim/urdf_test.cc, through a run
      {"robot joint the URDF lacks (locomotion)",
       {{"robot.yaml", laikago_robot({{"RL_knee", "RL_elbow"}})},
        {"run.yaml", "robot: robot.yaml\nscenario: locomotion\nduration_s: 0.1\nlocomotion:\n  gaits: [{t_s: 0, gait: " +
                         kTrotGait + "}]\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.RL.joints[2]", "RL_elbow"}},
      // issue 11: validate said ok and a locomotion run exited 0
      {"base_link not the root (stand)",
       {{"robot.yaml", laikago_robot({{"base_link: chassis", "base_link: FR_toe"}})},
        {"run.yaml", "robot: robot.yaml\nduration_s: 0.1\n"}},
       "run.yaml", {}, {"robot.yaml", "base_link", "'FR_toe'", "root link"}},
      {"base_link not the root (locomotion)",
       {{"robot.yaml", laikago_robot({{"base_link: chassis", "base_link: FR_toe"}})},
        {"run.yaml", "robot: robot.yaml\nscenario: locomotion\nduration_s: 0.1\nlocomotion:\n  gaits: [{t_s: 0, gait: " +
                         kTrotGait + "}]\n"}},
       "run.yaml", {}, {"robot.yaml", "base_link", "'FR_toe'", "root link"}},
      // tests/swing/bad_input_test.cc
      {"swing plant", {{"run.yaml", kSwing + "  plant: mujoco\n"}}, "run.yaml", {}, {"run.yaml", "swing_leg.plant", "'mujoco'", "analytic, bullet"}},
      {"swing radius", {{"run.yaml", kSwing + "  reference:\n    radius_m: -0.01\n"}}, "run.yaml", {},
       {"swing_leg.reference.radius_m", "'-0.01'", ">= 0"}},
      {"swing unreachable circle", {{"run.yaml", kSwing + "  reference:\n    centre_m: [0.0, 0.0, -0.46]\n    radius_m: 0.14\n"}},
       "run.yaml", {}, {"swing_leg.reference", "(0, 0, -0.46)", "radius_m 0.14", "cannot follow"}},
      {"swing bullet without URDF", {{"run.yaml", kSwing + "  plant: bullet\n"}}, "run.yaml", {}, {"swing_leg.urdf", "missing"}},
      {"swing URDF missing", {{"run.yaml", kSwing + "  plant: bullet\n  urdf: nope.urdf\n"}}, "run.yaml", {}, {"nope.urdf"}},
      {"swing joint", {{"run.yaml", kSwing + "  plant: bullet\n  urdf: " + kThesisLegUrdf + "\n  joints: [joint1, jointX, joint3]\n"}},
       "run.yaml", {}, {"swing_leg.joints[1]", "'jointX'"}},
      {"swing foot", {{"run.yaml", kSwing + "  plant: bullet\n  urdf: " + kThesisLegUrdf + "\n  foot_link: toe\n"}}, "run.yaml", {},
       {"swing_leg.foot_link", "'toe'"}},
      {"swing unknown key", {{"run.yaml", kSwing + "  radius_m: 0.02\n"}}, "run.yaml", {}, {"swing_leg.radius_m", "unknown key"}},
      {"swing controller", {{"run.yaml", kSwing + "  controller: pid\n"}}, "run.yaml", {},
       {"swing_leg.controller", "'pid'", "proposed, jacobian_transpose"}},
      {"swing torque limit", {{"run.yaml", kSwing + "  torque_limit_Nm: [5, 0, 5]\n"}}, "run.yaml", {},
       {"swing_leg.torque_limit_Nm[1]", "'0'"}},
      // the command line's values
      {"--set unknown key", {{"run.yaml", kStand}}, "run.yaml", {"--set", "this.key.does.not.exist=1"},
       {"this", "unknown key", "command line: --set this.key.does.not.exist: unknown key 'this'"}},
      // issue 14.1 and 13: --set reaches list elements, and its mistakes blame the command line
      {"--set unknown nested key", {{"run.yaml", kStand}}, "run.yaml", {"--set", "locomotion.mpc.bogus=1"},
       {"command line: --set locomotion.mpc.bogus: unknown key 'bogus' in locomotion.mpc", "rate_hz"}},
      {"--set index past the end", {{"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: " + kTrotGait + "}]\n  commands: [{t_s: 0}, {t_s: 1}]\n"}},
       "run.yaml", {"--set", "locomotion.commands[2].vx_mps=0.8"},
       {"command line: --set locomotion.commands[2].vx_mps", "index 2 is past the end of locomotion.commands", "has 2 items"}},
      {"--set index into a list the file lacks", {{"run.yaml", kStand}}, "run.yaml", {"--set", "locomotion.pushes[0].force_N=[0,150,0]"},
       {"command line: --set locomotion.pushes[0].force_N", "index 0 is past the end of locomotion.pushes", "locomotion.pushes=[...]"}},
      {"--set index on a number", {{"run.yaml", kStand}}, "run.yaml", {"--set", "physics.dt_s[0]=0.001"},
       {"command line: --set physics.dt_s[0]", "physics.dt_s is a single value, not a list"}},
      {"--set list of mappings without an index", {{"run.yaml", kStand}}, "run.yaml", {"--set", "locomotion.commands.vx_mps=1"},
       {"command line: --set locomotion.commands.vx_mps", "is a list", "locomotion.commands[index].vx_mps"}},
      {"--set index not a number", {{"run.yaml", kStand}}, "run.yaml", {"--set", "locomotion.commands[x].vx_mps=1"},
       {"command line: --set locomotion.commands[x].vx_mps", "index 'x'"}},
      {"--set value out of range names the command line", {{"run.yaml", kStand}}, "run.yaml", {"--set", "physics.dt_s=1"},
       {"command line: --set physics.dt_s", "'1'", "[1e-05, 0.01]"}},
      // issue 13: duplicate YAML keys in any file
      {"duplicate key in a config", {{"run.yaml", kStand + "physics:\n  dt_s: 0.001\n  solver_iterations: 30\n  dt_s: 0.002\n"}},
       "run.yaml", {}, {"run.yaml", "physics.dt_s", "given twice", "lines 4 and 6"}},
      {"duplicate top-level key", {{"run.yaml", kStand + "duration_s: 0.2\n"}}, "run.yaml", {},
       {"run.yaml", "duration_s", "given twice", "lines 2 and 3"}},
      {"duplicate key in a robot YAML",
       {{"robot.yaml", laikago_robot({{"  friction: 1.0", "  friction: 1.0\n  friction: 0.5"}})}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "contact.friction", "given twice"}},
      {"duplicate key in a list item",
       {{"robot.yaml", laikago_robot({{"foot: FR_toe}", "foot: FR_toe, foot: FL_toe}"}})}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.FR.foot", "given twice"}},
      {"duplicate key in a gait file",
       {{"g.yaml", "duty_factor: [0.6, 0.6, 0.6, 0.6]\ninitial_phase: [0, 0, 0, 0]\ninitial_state: [stance, stance, stance, stance]\n"
                   "duty_factor: [0.5, 0.5, 0.5, 0.5]\n"},
        {"run.yaml", kLocomotion + "  gaits: [{t_s: 0, gait: g.yaml}]\n"}},
       "run.yaml", {}, {"g.yaml", "duty_factor", "given twice", "lines 1 and 4"}},
      // issue 13: integers are range-checked in their own type, never truncated
      {"--set int past its type", {{"run.yaml", kStand}}, "run.yaml", {"--set", "physics.solver_iterations=4294967296"},
       {"command line: --set physics.solver_iterations", "'4294967296'", "2147483647"}},
      {"--set unsigned past its type", {{"run.yaml", kStand}}, "run.yaml", {"--set", "seed=4294967297"},
       {"command line: --set seed", "'4294967297'", "4294967295"}},
      {"int past its type in a file", {{"run.yaml", kStand + "physics: {solver_iterations: 4294967297}\n"}}, "run.yaml", {},
       {"run.yaml", "physics.solver_iterations", "'4294967297'", "2147483647"}},
      {"unsigned negative", {{"run.yaml", kStand + "seed: -1\n"}}, "run.yaml", {}, {"run.yaml", "seed", "'-1'"}},
      // issue 13: durations whose step count does not fit, or is 0
      {"--duration 1e17", {{"run.yaml", kStand}}, "run.yaml", {"--duration", "1e17"},
       {"command line: --duration", "1e+17", "1e+20 physics steps", "at most 9007199254740992 steps"}},
      {"--duration tiny", {{"run.yaml", kStand}}, "run.yaml", {"--duration", "1e-9"},
       {"command line: --duration", "1e-09 s", "less than one physics step of 0.001 s", "0.0005 s"}},
      {"duration_s tiny in a file", {{"run.yaml", "robot: " + kLaikagoYaml + "\nphysics: {dt_s: 0.01}\nduration_s: 0.004\n"}}, "run.yaml", {},
       {"run.yaml: duration_s", "0.004 s", "less than one physics step of 0.01 s"}},
      {"--set duration_s huge", {{"run.yaml", kStand}}, "run.yaml", {"--set", "duration_s=1e300"},
       {"command line: --set duration_s", "at most 9007199254740992 steps"}},
      // issue 13: a robot YAML's legs checked against each other and the URDF, naming its keys
      {"FR given FL's joints",
       {{"robot.yaml", laikago_robot({{"FR: {joints: [FR_abduction, FR_hip, FR_knee], foot: FR_toe}",
                                       "FR: {joints: [FL_abduction, FL_hip, FL_knee], foot: FL_toe}"}})},
        {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.FL.joints[0]", "'FL_abduction'", "legs.FR.joints[0]"}},
      {"a joint named twice in a leg",
       {{"robot.yaml", laikago_robot({{"[FR_abduction, FR_hip, FR_knee]", "[FR_abduction, FR_knee, FR_knee]"}})},
        {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.FR.joints[2]", "'FR_knee'", "legs.FR.joints[1]"}},
      {"a joint named thrice",
       {{"robot.yaml", laikago_robot({{"[RL_abduction, RL_hip, RL_knee]", "[RL_hip, RL_hip, RL_hip]"}})},
        {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.RL.joints[1]", "'RL_hip'", "legs.RL.joints[0]"}},
      {"a foot that is the chassis",
       {{"robot.yaml", laikago_robot({{"foot: RR_toe", "foot: chassis"}})}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.RR.foot", "'chassis'", "base link"}},
      {"two legs with one foot",
       {{"robot.yaml", laikago_robot({{"foot: RR_toe", "foot: RL_toe"}})}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.RL.foot", "'RL_toe'", "legs.RR.foot"}},
      {"a leg's joints not on one chain",
       {{"robot.yaml", laikago_robot({{"[FL_abduction, FL_hip, FL_knee]", "[FL_abduction, FL_knee, FL_hip]"}})},
        {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.FL", "laikago.urdf", "'FL_knee'", "not below"}},
      {"a leg's foot on another leg",
       {{"robot.yaml", laikago_robot({{"foot: FL_toe", "foot: FR_upper_leg"}})}, {"run.yaml", "robot: robot.yaml\n"}},
       "run.yaml", {}, {"robot.yaml", "legs.FL", "'FR_upper_leg'", "not below"}},
      // issue 13: paths that are not UTF-8 are refused up front (summary.json is UTF-8 JSON)
      {"config path not UTF-8", {{"r\xff.yaml", kStand}}, "r\xff.yaml", {},
       {"command line: config", "r\\xff.yaml", "not valid UTF-8", "byte 0xff"}},
      {"--out not UTF-8", {{"run.yaml", kStand}}, "run.yaml", {"--out", "@DIR@/o\xfeut"},
       {"command line: --out", "o\\xfeut", "not valid UTF-8"}},
      {"--video not UTF-8", {{"run.yaml", kStand}}, "run.yaml", {"--video", "@DIR@/v\xc3.mp4"},
       {"command line: --video", "v\\xc3.mp4", "not valid UTF-8"}},
      {"robot path not UTF-8", {{"run.yaml", "robot: r\xff.yaml\n"}}, "run.yaml", {}, {"run.yaml: robot", "r\\xff.yaml", "not valid UTF-8"}},
      {"--set wrong type", {{"run.yaml", kStand}}, "run.yaml", {"--set", "duration_s=ten"}, {"duration_s", "'ten'"}},
      {"--set without =", {{"run.yaml", kStand}}, "run.yaml", {"--set", "nokey"}, {"--set nokey", "key.path=value"}},
      {"--duration not a number", {{"run.yaml", kStand}}, "run.yaml", {"--duration", "abc"}, {"command line", "--duration", "'abc'"}},
      {"--duration nan", {{"run.yaml", kStand}}, "run.yaml", {"--duration", "nan"}, {"--duration", "'nan'"}},
      {"--duration inf", {{"run.yaml", kStand}}, "run.yaml", {"--duration", "inf"}, {"--duration", "'inf'"}},
      {"--duration negative", {{"run.yaml", kStand}}, "run.yaml", {"--duration", "-1"}, {"--duration", "'-1'"}},
      {"--video under a file", {{"run.yaml", kStand}, {"file", ""}}, "run.yaml", {"--video", "@DIR@/file/v.mp4"},
       {"--video", "is not a directory"}},
      {"--frames under a file", {{"run.yaml", kStand}, {"file", ""}}, "run.yaml", {"--frames", "@DIR@/file/frames"},
       {"--frames", "is not a directory"}},
      // the command line's syntax
      {"unknown option", {{"run.yaml", kStand}}, "run.yaml", {"--bogus"}, {"command line", "--bogus"}},
      {"missing option argument", {{"run.yaml", kStand}}, "run.yaml", {"--duration"}, {"command line", "--duration"}},
      {"extra argument", {{"run.yaml", kStand}}, "run.yaml", {"surplus"}, {"command line", "surplus"}},
      {"--out under a file", {{"run.yaml", kStand}, {"file", ""}}, "run.yaml", {"--out", "@DIR@/file/out"},
       {"--out", "is not a directory"}},
  };
}

std::vector<std::string> substituted(std::vector<std::string> args, const std::filesystem::path& dir) {
  for (std::string& a : args)
    if (const auto at = a.find("@DIR@"); at != std::string::npos) a.replace(at, 5, dir.string());
  return args;
}

// The guide's exit-code table: rows "| <code> | ... |" after the "Exit code" heading.
std::set<int> documented_exit_codes() {
  std::istringstream readme(read(test::source_dir() / "docs/guides/running.md"));
  std::set<int> codes;
  bool in_table = false;
  const std::regex row(R"(^\| *(\d+) *\|)");
  for (std::string line; std::getline(readme, line);) {
    if (line.rfind("#", 0) == 0) in_table = line.find("Exit code") != std::string::npos;
    std::smatch m;
    if (in_table && std::regex_search(line, m, row)) codes.insert(std::stoi(m[1]));
  }
  return codes;
}

}  // namespace
}  // namespace quadsim

using namespace quadsim;

TEST_CASE("validate and run: every bad input exits 2 with the same one line and writes nothing", "[cli][bad-input][parity]") {
  const auto root = test::scratch_dir("cli_parity");
  const std::vector<BadInput> cases = bad_inputs();
  std::set<std::string> names;
  for (const BadInput& c : cases) {
    INFO("case: " << c.name);
    REQUIRE(names.insert(c.name).second);  // names are unique, so each case has its own directory
    const auto dir = root / ("case" + std::to_string(names.size()));
    const auto capture = root / ("capture" + std::to_string(names.size()));
    std::filesystem::create_directories(dir);
    std::filesystem::create_directories(capture);
    for (const auto& [file, text] : c.files) write(dir / file, text);
    const std::string config = std::filesystem::path(c.config).is_absolute() ? c.config : (dir / c.config).string();
    const auto out = dir / "out";
    const std::set<std::string> before = tree(dir);

    const std::vector<std::string> extra = substituted(c.args, dir);
    std::vector<std::string> validate_args = {"validate", config};
    validate_args.insert(validate_args.end(), extra.begin(), extra.end());
    // The case's arguments last, so one that lacks its value (--duration) lacks it in both.
    // A case naming its own --out gets no other.
    std::vector<std::string> run_args = {"run", config, "--quiet"};
    if (std::find(extra.begin(), extra.end(), "--out") == extra.end()) run_args.insert(run_args.end(), {"--out", out.string()});
    run_args.insert(run_args.end(), extra.begin(), extra.end());
    const Outcome v = run_quadsim(validate_args, capture);
    const Outcome r = run_quadsim(run_args, capture);

    INFO("validate stderr: " << v.err);
    INFO("run stderr: " << r.err);
    CHECK(v.exit_code == kExitBadInput);
    CHECK(r.exit_code == kExitBadInput);
    CHECK(v.err == r.err);  // the same message, word for word
    CHECK(std::count(v.err.begin(), v.err.end(), '\n') == 1);
    CHECK(v.err.rfind("quadsim: error: ", 0) == 0);
    for (const std::string& word : c.expected) CHECK_THAT(v.err, Catch::Contains(word));
    CHECK(v.out.empty());
    CHECK(r.out.empty());
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(tree(dir) == before);  // nothing written anywhere in the case's directory
  }
}

TEST_CASE("command-line syntax errors exit 2 with one line", "[cli][bad-input]") {
  const auto dir = test::scratch_dir("cli_syntax");
  const std::string stand = kSource + "/configs/stand.yaml";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{}, "expected a command"},
      {{"frob"}, "frob"},
      {{"run"}, "expected a config file"},
      {{"validate"}, "expected a config file"},
      {{"run", "--bogus"}, "--bogus"},
      {{"run", stand, "--out"}, "--out"},
      {{"render-figures", stand}, "--times"},
      {{"bench"}, "what"},
      {{"bench", "foo"}, "foo"},
      {{"bench", "physics", "--steps", "5"}, "--steps"},
      {{"bench", "physics", "--steps", "many"}, "--steps"},
  };
  for (const auto& [args, word] : cases) {
    std::string joined;
    for (const std::string& a : args) joined += a + " ";
    INFO("quadsim " << joined);
    const Outcome o = run_quadsim(args, dir);
    INFO("stderr: " << o.err);
    CHECK(o.exit_code == kExitBadInput);
    CHECK(std::count(o.err.begin(), o.err.end(), '\n') == 1);
    CHECK_THAT(o.err, Catch::StartsWith("quadsim: error: command line: ") && Catch::Contains(word));
    CHECK(o.out.empty());
  }
}

TEST_CASE("quadsim --version prints the version and the git revision", "[cli]") {
  const auto dir = test::scratch_dir("cli_version");
  const Outcome o = run_quadsim({"--version"}, dir);
  CHECK(o.exit_code == kExitOk);
  CHECK(o.err.empty());
  // "quadsim 0.1.0 (git 3cefea22caa3)", or "(git unknown)" outside a git checkout.
  CHECK(std::regex_match(o.out, std::regex(R"(quadsim \d+\.\d+\.\d+ \(git [0-9a-z-]+\)\n)")));
}

namespace {

// The figures of a short `quadsim bench physics`, run in scratch directory `name`.
nlohmann::json bench_physics_figures(const std::string& name) {
  const Outcome o = run_quadsim({"bench", "physics", "--steps", "100"}, test::scratch_dir(name));
  INFO(o.out << o.err);
  REQUIRE(o.exit_code == kExitOk);
  return nlohmann::json::parse(o.out);
}

}  // namespace

TEST_CASE("quadsim bench names the malloc its figures were measured with: tcmalloc's in the executable", "[cli][bench]") {
  const nlohmann::json figures = bench_physics_figures("cli_bench_malloc");
  INFO(figures.dump());
  REQUIRE(figures.contains("malloc_library"));
  const std::string library = figures["malloc_library"].get<std::string>();
  CHECK(!library.empty());
  CHECK((library == "libtcmalloc_minimal.so.4") == static_cast<bool>(QUADSIM_EXE_TCMALLOC));
}

TEST_CASE("quadsim bench physics times the step pinned to each CPU of its mask, and their speed ratio", "[cli][bench]") {
  const nlohmann::json figures = bench_physics_figures("cli_bench_by_cpu");
  INFO(figures.dump());
  cpu_set_t mask;
  CPU_ZERO(&mask);
  REQUIRE(sched_getaffinity(0, sizeof mask, &mask) == 0);  // the child inherits this test's mask
  const nlohmann::json& by_cpu = figures.at("project_by_cpu");
  CHECK(static_cast<int>(by_cpu.size()) == std::min(CPU_COUNT(&mask), 8));
  std::set<int> seen;
  double fastest = 1e300, slowest = 0.0;
  for (const nlohmann::json& c : by_cpu) {
    const int cpu = c.at("cpu").get<int>();
    CHECK(CPU_ISSET(cpu, &mask));
    seen.insert(cpu);
    const double us = c.at("step_us_median").get<double>();
    CHECK(us > 0.0);
    fastest = std::min(fastest, us);
    slowest = std::max(slowest, us);
  }
  CHECK(seen.size() == by_cpu.size());  // each CPU once
  if (by_cpu.size() >= 2) {
    CHECK(figures.at("cpu_speed_ratio").get<double>() == Approx(slowest / fastest));
  } else {
    CHECK(figures.at("cpu_speed_ratio").is_null());
  }
}

TEST_CASE("every exit code in the guide's table comes from a real case", "[cli][exit-codes]") {
  // A disk a crashed earlier run left mounted in the scratch directory would keep it from being cleared.
  ::umount2((std::filesystem::path(QUADSIM_BINARY_DIR) / "test_scratch" / "cli_exit_codes" / "disk").c_str(), MNT_DETACH);
  const auto root = test::scratch_dir("cli_exit_codes");
  const std::string stand = kSource + "/configs/stand.yaml";
  // The divergence robot of tests/app/run_test.cc: limits off, damping far past the step's stability limit.
  write(root / "robot.yaml", laikago_robot({{"torque_limit_Nm: [100.0, 100.0, 100.0]", "torque_limit_Nm: [1e9, 1e9, 1e9]"},
                                            {"velocity_limit_rps: [100.0, 100.0, 100.0]", "velocity_limit_rps: [1e9, 1e9, 1e9]"}}));
  write(root / "diverge.yaml", "robot: robot.yaml\nduration_s: 2\nphysics: {dt_s: 0.005}\n"
                               "stand: {kd_Nms_per_rad: [2000, 2000, 2000]}\nevaluation: {stop_on_fall: false}\n");
  const std::string out = (root / "out").string();
  struct ExitCase {
    int code;
    std::vector<std::string> args;
  };
  const std::vector<ExitCase> cases = {
      {kExitOk, {"validate", stand}},
      {kExitOk, {"run", stand, "--out", out, "--quiet", "--duration", "0.1"}},
      {kExitOk, {"--help"}},
      {kExitOk, {"--version"}},
      {kExitBadInput, {"run", stand, "--out", out, "--quiet", "--set", "physics.dt_s=0"}},
      {kExitBadInput, {"run", stand, "--bogus"}},
      {kExitDiverged, {"run", (root / "diverge.yaml").string(), "--out", out, "--quiet"}},
      // The base starts at 0.48 m, below this bound: fallen at once.
      {kExitFell, {"run", stand, "--out", out, "--quiet", "--duration", "0.2", "--set", "evaluation.min_base_height_m=1.0"}},
      {kExitVideoFailed, {"run", stand, "--out", out, "--quiet", "--duration", "0.1", "--video", out + "/v.mp4", "--set",
                          "video.ffmpeg=/nonexistent/ffmpeg"}},
  };
  // 70, an internal error, is a bug in quadsim: no input is known to produce it (the last ones,
  // unusable output directories, are bad input now), so no case can; it stays documented.
  const std::set<int> kNoCase = {70};
  std::set<int> produced;

  // 6: a write fails; the disk is filled for real (a 64 KiB tmpfs, root only, as CI runs).
  {
    const auto disk_dir = root / "disk";
    ::umount2(disk_dir.c_str(), MNT_DETACH);  // one a crashed earlier run left
    test::SmallDisk disk(disk_dir, "size=64k");
    REQUIRE(disk.mounted());
    const Outcome o = run_quadsim({"run", stand, "--out", (disk_dir / "out").string(), "--quiet", "--duration", "60"}, root);
    INFO("disk full, stderr: " << o.err);
    CHECK(o.exit_code == kExitOutputFailed);
    produced.insert(o.exit_code);
  }
  // 128 + signal: a run stopped by SIGHUP (129), SIGINT (130), SIGTERM (143) once it is stepping.
  for (const int signal : {SIGHUP, SIGINT, SIGTERM}) {
    const auto signal_out = root / ("signal" + std::to_string(signal));
    test::QuadsimProcess run({"run", stand, "--out", signal_out.string(), "--quiet", "--duration", "300"}, root);
    REQUIRE(run.started());
    // The header is about 2 KiB; a longer log means the loop is stepping.
    constexpr std::uintmax_t kSteppingLogBytes = 8 * 1024;
    constexpr double kStartTimeout_s = 60.0;
    REQUIRE(test::wait_until(
        [&] {
          std::error_code ec;
          return std::filesystem::file_size(signal_out / "log.csv", ec) > kSteppingLogBytes && !ec;
        },
        kStartTimeout_s));
    REQUIRE(::kill(run.pid(), signal) == 0);
    const int status = run.wait();
    INFO("signal " << signal << ", stderr: " << run.err());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == kExitSignalBase + signal);
    produced.insert(WEXITSTATUS(status));
  }

  for (const ExitCase& c : cases) {
    std::string joined;
    for (const std::string& a : c.args) joined += a + " ";
    INFO("quadsim " << joined);
    const Outcome o = run_quadsim(c.args, root);
    INFO("stderr: " << o.err);
    CHECK(o.exit_code == c.code);
    produced.insert(c.code);
  }
  // 7: a sweep's Slurm submission fails; here sbatch is not on PATH (tests/app/sweep_test.cc has a
  // real cluster refusing a partition too).
  {
    write(root / "sweep.yaml", "base: " + stand + "\naxes: [{key: duration_s, values: [0.1]}]\n");
    const Outcome o = run_quadsim({"sweep", (root / "sweep.yaml").string(), "--out", (root / "sweep").string(), "--backend",
                                   "slurm", "--quiet"},
                                  root, {"PATH=" + root.string()});
    INFO("sweep without sbatch, stderr: " << o.err);
    CHECK(o.exit_code == kExitSlurmFailed);
    produced.insert(o.exit_code);
  }
  std::set<int> accounted = produced;
  accounted.insert(kNoCase.begin(), kNoCase.end());
  CHECK(documented_exit_codes() == accounted);
}
