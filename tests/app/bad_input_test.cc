// Bad input: every case gets one InputError line naming file, key, value and
// what was expected; the CLI exits non-zero and leaves no output behind.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sys/wait.h>

#include "app/run/run.h"
#include "core/input_error.h"
#include "app/config/run_config.h"
#include "app/scenarios/scenario.h"
#include "app/simulation/simulation_impl.h"
#include "sim/quadruped.h"
#include "sim/urdf.h"
#include "input_error_of.h"
#include "test_paths.h"

using namespace quadsim;

using quadsim::test::input_error_of;

namespace {

std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string robot_yaml_path() { return (test::source_dir() / "robots/laikago/laikago.yaml").string(); }

std::string scenario(const std::string& extra) { return "robot: " + robot_yaml_path() + "\n" + extra; }

const std::string kLaikagoUrdf = (test::source_dir() / "robots/laikago/laikago.urdf").string();

}  // namespace

TEST_CASE("missing config file", "[bad-input]") {
  const auto msg = input_error_of([] { app::load_run_config("/nonexistent/dir/nope.yaml"); });
  CHECK_THAT(msg, Catch::Contains("/nonexistent/dir/nope.yaml") && Catch::Contains("not found"));
}

TEST_CASE("missing URDF named by the robot YAML", "[bad-input]") {
  const auto dir = test::scratch_dir("missing_urdf");
  const auto robot = write(dir, "robot.yaml", "urdf: missing.urdf\nbase_link: chassis\n");
  const auto msg = input_error_of([&] { app::load_robot(robot); });
  CHECK_THAT(msg, Catch::Contains("robot.yaml") && Catch::Contains("urdf") && Catch::Contains("missing.urdf"));
  const auto msg2 = input_error_of([&] { sim::load_urdf(dir / "missing.urdf"); });
  CHECK_THAT(msg2, Catch::Contains("missing.urdf") && Catch::Contains("cannot open"));
}

TEST_CASE("malformed YAML", "[bad-input]") {
  const auto dir = test::scratch_dir("malformed");
  const auto file = write(dir, "bad.yaml", "duration_s: 3\nphysics: [1, 2\n");
  const auto msg = input_error_of([&] { app::load_run_config(file); });
  CHECK_THAT(msg, Catch::Contains("bad.yaml") && Catch::Contains("malformed YAML") && Catch::Contains("line"));
}

TEST_CASE("unknown key, also nested", "[bad-input]") {
  const auto dir = test::scratch_dir("unknown");
  auto msg = input_error_of([&] { app::load_run_config(write(dir, "a.yaml", scenario("duraton_s: 3\n"))); });
  CHECK_THAT(msg, Catch::Contains("a.yaml") && Catch::Contains("duraton_s") && Catch::Contains("unknown key") &&
                      Catch::Contains("duration_s"));
  msg = input_error_of([&] { app::load_run_config(write(dir, "b.yaml", scenario("physics: {dt: 0.001}\n"))); });
  CHECK_THAT(msg, Catch::Contains("physics.dt") && Catch::Contains("expected one of: dt_s"));
}

TEST_CASE("wrong type", "[bad-input]") {
  const auto dir = test::scratch_dir("type");
  auto msg = input_error_of([&] { app::load_run_config(write(dir, "a.yaml", scenario("duration_s: ten\n"))); });
  CHECK_THAT(msg, Catch::Contains("duration_s") && Catch::Contains("'ten'") && Catch::Contains("expected a number"));
  msg = input_error_of([&] { app::load_run_config(write(dir, "b.yaml", scenario("stand: 3\n"))); });
  CHECK_THAT(msg, Catch::Contains("stand") && Catch::Contains("expected a mapping"));
  msg = input_error_of([&] { app::load_run_config(write(dir, "c.yaml", scenario("evaluation: {stop_on_fall: maybe}\n"))); });
  CHECK_THAT(msg, Catch::Contains("evaluation.stop_on_fall") && Catch::Contains("true or false"));
}

TEST_CASE("out-of-range values: dt <= 0, NaN gain, negative mass", "[bad-input]") {
  const auto dir = test::scratch_dir("range");
  auto msg = input_error_of([&] { app::load_run_config(write(dir, "a.yaml", scenario("physics: {dt_s: 0}\n"))); });
  CHECK_THAT(msg, Catch::Contains("a.yaml") && Catch::Contains("physics.dt_s") && Catch::Contains("'0'") &&
                      Catch::Contains("[1e-05, 0.01]"));
  msg = input_error_of([&] { app::load_run_config(write(dir, "b.yaml", scenario("physics: {dt_s: -0.001}\n"))); });
  CHECK_THAT(msg, Catch::Contains("physics.dt_s") && Catch::Contains("'-0.001'"));
  msg = input_error_of(
      [&] { app::load_run_config(write(dir, "c.yaml", scenario("stand: {kp_Nm_per_rad: [.nan, 1, 1]}\n"))); });
  CHECK_THAT(msg, Catch::Contains("stand.kp_Nm_per_rad[0]") && Catch::Contains("'.nan'") && Catch::Contains(">= 0"));

  std::ifstream in(kLaikagoUrdf);
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "<mass value=\"1.527\"/>";
  urdf.replace(urdf.find(from), from.size(), "<mass value=\"-1.527\"/>");
  const auto bad_urdf = write(dir, "negative_mass.urdf", urdf);
  msg = input_error_of([&] { sim::load_urdf(bad_urdf); });
  CHECK_THAT(msg, Catch::Contains("negative_mass.urdf") && Catch::Contains("_upper_leg") &&
                      Catch::Contains("mass") && Catch::Contains("-1.527"));
}

TEST_CASE("robot YAML naming a joint the URDF lacks, through a run", "[bad-input]") {
  const auto dir = test::scratch_dir("bad_joint");
  std::ifstream in(robot_yaml_path());
  std::string robot((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  robot.replace(robot.find("FL_knee"), 7, "FL_ankle");
  robot.replace(robot.find("urdf: laikago.urdf"), 18, "urdf: " + kLaikagoUrdf);
  const auto robot_file = write(dir, "robot.yaml", robot);
  const auto cfg = app::load_run_config(write(dir, "run.yaml", "robot: robot.yaml\nduration_s: 0.1\n"));
  app::RunOptions o;
  o.out_dir = dir / "out";
  const auto msg = input_error_of([&] { app::run_scenario(cfg, o); });
  CHECK_THAT(msg, Catch::Contains("robot.yaml") && Catch::Contains("legs.FL.joints[2]") && Catch::Contains("FL_ankle"));
  CHECK_FALSE(std::filesystem::exists(o.out_dir));  // nothing written for a run that never started
}

TEST_CASE("URDF with a broken joint tree", "[bad-input]") {
  const auto dir = test::scratch_dir("broken_tree");
  const std::string link = R"(<link name="%"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>)";
  auto named = [&](const std::string& n) { std::string s = link; s.replace(s.find('%'), 1, n); return s; };
  // A joint whose parent link does not exist.
  auto file = write(dir, "dangling.urdf", "<robot name='r'>" + named("a") + named("b") +
                                              "<joint name='j' type='revolute'><parent link='ghost'/><child link='b'/>"
                                              "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
  auto msg = input_error_of([&] { sim::load_urdf(file); });
  CHECK_THAT(msg, Catch::Contains("dangling.urdf") && Catch::Contains("ghost"));
  // Two links and no joint: two roots.
  file = write(dir, "two_roots.urdf", "<robot name='r'>" + named("a") + named("b") + "</robot>");
  msg = input_error_of([&] { sim::load_urdf(file); });
  CHECK_THAT(msg, Catch::Contains("two_roots.urdf") && Catch::Contains("root"));
  // Not XML at all.
  file = write(dir, "garbage.urdf", "this is not a robot");
  msg = input_error_of([&] { sim::load_urdf(file); });
  CHECK_THAT(msg, Catch::Contains("garbage.urdf"));
}

TEST_CASE("CLI: bad input exits 2 with one line and writes nothing", "[bad-input][cli]") {
  const auto dir = test::scratch_dir("cli_bad");
  const auto cfg = write(dir, "run.yaml", scenario("physics: {dt_s: 0}\n"));
  const auto out = dir / "out";
  const auto err = dir / "stderr.txt";
  const std::string cmd = std::string(QUADSIM_EXE) + " run '" + cfg.string() + "' --out '" + out.string() +
                          "' --quiet > /dev/null 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  std::ifstream in(err);
  std::string line, all;
  int lines = 0;
  while (std::getline(in, line)) {
    ++lines;
    all += line;
  }
  CHECK(lines == 1);
  CHECK_THAT(all, Catch::Contains("run.yaml") && Catch::Contains("physics.dt_s") && Catch::Contains("'0'"));
  CHECK_FALSE(std::filesystem::exists(out));
}

TEST_CASE("locomotion: bad gait files and schedules", "[bad-input][locomotion]") {
  const auto dir = test::scratch_dir("bad_locomotion");
  auto run_config = [&](const std::string& name, const std::string& locomotion) {
    return write(dir, name, scenario("scenario: locomotion\nlocomotion:\n" + locomotion));
  };
  auto validate = [&](const std::filesystem::path& file) {
    app::prepare(app::load_run_config(file), file)->describe();
  };
  // A gait file that does not exist.
  auto msg = input_error_of([&] { validate(run_config("a.yaml", "  gaits: [{t_s: 0, gait: nowhere.yaml}]\n")); });
  CHECK_THAT(msg, Catch::Contains("nowhere.yaml") && Catch::Contains("not found"));
  // Three duty factors for four legs.
  write(dir, "three.yaml", "duty_factor: [0.6, 0.6, 0.6]\ninitial_phase: [0, 0, 0, 0]\n"
                           "initial_state: [stance, stance, stance, stance]\n");
  msg = input_error_of([&] { validate(run_config("b.yaml", "  gaits: [{t_s: 0, gait: three.yaml}]\n")); });
  CHECK_THAT(msg, Catch::Contains("three.yaml") && Catch::Contains("duty_factor") && Catch::Contains("expected 4"));
  // An initial state that is neither swing nor stance.
  write(dir, "flying.yaml", "duty_factor: [0.6, 0.6, 0.6, 0.6]\ninitial_phase: [0, 0, 0, 0]\n"
                            "initial_state: [stance, flying, stance, stance]\n");
  msg = input_error_of([&] { validate(run_config("c.yaml", "  gaits: [{t_s: 0, gait: flying.yaml}]\n")); });
  CHECK_THAT(msg, Catch::Contains("flying.yaml") && Catch::Contains("initial_state[1]") && Catch::Contains("'flying'"));
  // The schedule must start at 0 and run forward.
  const std::string trot = (test::source_dir() / "configs/gaits/trot.yaml").string();
  msg = input_error_of([&] { validate(run_config("d.yaml", "  gaits: [{t_s: 1, gait: " + trot + "}]\n")); });
  CHECK_THAT(msg, Catch::Contains("locomotion.gaits") && Catch::Contains("t_s 0"));
  msg = input_error_of([&] {
    validate(run_config("e.yaml", "  gaits: [{t_s: 0, gait: " + trot + "}]\n  commands: [{t_s: 2}, {t_s: 1}]\n"));
  });
  CHECK_THAT(msg, Catch::Contains("locomotion.commands[1].t_s") && Catch::Contains("increasing"));
  // Terrain type outside the choice.
  msg = input_error_of([&] {
    app::load_run_config(write(dir, "f.yaml", scenario("scenario: locomotion\nterrain: {type: lava}\n")));
  });
  CHECK_THAT(msg, Catch::Contains("terrain.type") && Catch::Contains("'lava'") && Catch::Contains("flat, heightfield, step"));
}

TEST_CASE("terrain: a height field its flat disc covers is refused when the config is read, with --set blamed",
          "[bad-input][terrain]") {
  // Before Terrain::check this config read and ran on flat ground: the 5 cm of relief never showed.
  const auto dir = test::scratch_dir("bad_input_terrain_check");
  const auto f = write(dir, "f.yaml", scenario("scenario: locomotion\nterrain: {type: heightfield, amplitude_m: 0.05, size_m: 1}\n"));
  std::string msg = input_error_of([&] { app::load_run_config(f); });
  CHECK_THAT(msg, Catch::StartsWith(f.string() + ": terrain.flat_radius_m: value 0.6 m leaves the height field flat"));
  msg = input_error_of([&] { app::load_run_config(f, {"terrain.flat_radius_m=0.58"}); });
  CHECK_THAT(msg, Catch::StartsWith("command line: --set terrain.flat_radius_m: value 0.58 m"));
  CHECK_NOTHROW(app::load_run_config(f, {"terrain.flat_radius_m=0.5"}));
}

namespace {

// The shipped Laikago's robot YAML, its URDF named absolutely, with each `from` (which must occur) replaced by `to`.
std::string laikago_robot_with(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::ifstream in(robot_yaml_path());
  std::string robot((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  robot.replace(robot.find("urdf: laikago.urdf"), 18, "urdf: " + kLaikagoUrdf);
  for (const auto& [from, to] : edits) {
    const auto at = robot.find(from);
    REQUIRE(at != std::string::npos);
    robot.replace(at, from.size(), to);
  }
  return robot;
}

std::string read_all(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs the quadsim binary with args (each single-quoted); returns the exit code and stderr.
std::pair<int, std::string> run_quadsim(const std::filesystem::path& dir, const std::string& args) {
  const auto err = dir / "stderr.txt";
  const std::string cmd = std::string(QUADSIM_EXE) + " " + args + " > /dev/null 2> '" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_all(err)};
}

}  // namespace

// Issue 22.3: another robot's figures walked a small robot at the Laikago's height.
TEST_CASE("robot YAML without nominal figures is refused, naming each missing one", "[bad-input][robot]") {
  const auto dir = test::scratch_dir("robot_no_nominal");
  const std::string full = laikago_robot_with({});
  const std::string without = full.substr(0, full.find("# Operating figures"));
  REQUIRE(without.find("nominal") == std::string::npos);
  auto msg = input_error_of([&] { app::load_robot(write(dir, "no_nominal.yaml", without)); });
  CHECK_THAT(msg, Catch::StartsWith((dir / "no_nominal.yaml").string() + ": nominal: missing ") &&
                      Catch::Contains("body_height_m") && Catch::Contains("drop_height_m") &&
                      Catch::Contains("stand_kp_Nm_per_rad") && Catch::Contains("stand_kd_Nms_per_rad") &&
                      Catch::Contains("nominal: {body_height_m: "));  // the accepted form
  // A section with some figures names only those it lacks.
  msg = input_error_of([&] { app::load_robot(write(dir, "partial.yaml", without + "nominal: {body_height_m: 0.25}\n")); });
  CHECK_THAT(msg, Catch::Contains("nominal: missing drop_height_m, stand_kp_Nm_per_rad, stand_kd_Nms_per_rad;"));
  // validate says so too, before anything runs.
  write(dir, "run.yaml", "robot: no_nominal.yaml\n");
  const auto [code, err] = run_quadsim(dir, "validate '" + (dir / "run.yaml").string() + "'");
  CHECK(code == 2);
  CHECK_THAT(err, Catch::Contains("nominal: missing body_height_m"));
  // The shipped robots give every figure.
  for (const char* robot : {"robots/laikago/laikago.yaml", "robots/a1/a1.yaml"})
    CHECK_NOTHROW(app::load_robot(test::source_dir() / robot));
}

// Issue 22.4: the message for a joint without limits taught a nested form the loader refused.
TEST_CASE("joint without limits: the message shows the flat position_limits_rad form, which loads", "[bad-input][robot]") {
  const auto dir = test::scratch_dir("robot_limits_form");
  // FR_abduction continuous: no position limits in the URDF.
  std::string urdf = read_all(kLaikagoUrdf);
  const std::string revolute = "<joint name=\"FR_abduction\" type=\"revolute\">";
  REQUIRE(urdf.find(revolute) != std::string::npos);
  urdf.replace(urdf.find(revolute), revolute.size(), "<joint name=\"FR_abduction\" type=\"continuous\">");
  const auto urdf_file = write(dir, "no_limits.urdf", urdf);
  const auto build = [&](const std::string& limits) {
    const auto robot = app::load_robot(write(dir, "robot.yaml", laikago_robot_with({{"urdf: " + kLaikagoUrdf, "urdf: " + urdf_file.string()},
                                                                                     {"position_limits_rad: []", limits}})));
    sim::Quadruped(sim::load_urdf(robot.urdf.path), robot, sim::PhysicsOptions{});
  };
  auto msg = input_error_of([&] { build("position_limits_rad: []"); });
  CHECK_THAT(msg, Catch::Contains("position_limits_rad") && Catch::Contains("FR_abduction") &&
                      Catch::Contains("legs.FR.joints[0]") && Catch::Contains("position_limits_rad: [-0.87, 1.05, -1.3, 3.4, -2.16, 0.0]"));
  CHECK_THAT(msg, !Catch::Contains("[["));
  // The form the message shows is accepted.
  CHECK_NOTHROW(build("position_limits_rad: [-0.87, 1.05, -1.3, 3.4, -2.16, 0.0]"));
  // The nested form is refused with the flat one, not as "expected a finite number".
  msg = input_error_of([&] { build("position_limits_rad: [[-0.87, 1.05], [-1.3, 3.4], [-2.16, 0.0]]"); });
  CHECK_THAT(msg, Catch::Contains("position_limits_rad: value [[-0.87, 1.05], [-1.3, 3.4], [-2.16, 0.0]]") &&
                      Catch::Contains("one flat list of 6 numbers"));
  CHECK_THAT(msg, !Catch::Contains("finite number"));
  msg = input_error_of([&] { build("position_limits_rad: [-0.87, 1.05]"); });
  CHECK_THAT(msg, Catch::Contains("value [-0.87, 1.05] (2 numbers)") && Catch::Contains("one flat list of 6 numbers"));
}

TEST_CASE("a gait that is not found: the key, the path and the gait files, with the nearest", "[bad-input][locomotion]") {
  const auto dir = test::scratch_dir("gait_not_found");
  std::filesystem::create_directories(dir / "gaits");
  std::filesystem::copy_file(test::source_dir() / "configs/gaits/trot.yaml", dir / "gaits/trot.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(test::source_dir() / "configs/gaits/pace.yaml", dir / "gaits/pace.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  const auto validate = [&](const std::string& gait) {
    const auto file = write(dir, "run.yaml", scenario("scenario: locomotion\nlocomotion:\n  gaits: [{t_s: 0, gait: " + gait + "}]\n"));
    app::prepare(app::load_run_config(file), file)->describe();
  };
  auto msg = input_error_of([&] { validate("trot"); });
  CHECK_THAT(msg, Catch::Contains("run.yaml: locomotion.gaits[0].gait: file 'trot' not found (did you mean 'gaits/trot.yaml'?)") &&
                      Catch::Contains("one of gaits/pace.yaml, gaits/trot.yaml"));
  msg = input_error_of([&] { validate("gaits/trott.yaml"); });
  CHECK_THAT(msg, Catch::Contains("file 'gaits/trott.yaml' not found (did you mean 'gaits/trot.yaml'?)"));
}

TEST_CASE("unknown keys, choices and commands get a did-you-mean", "[bad-input][cli]") {
  const auto dir = test::scratch_dir("did_you_mean");
  auto msg = input_error_of([&] { app::load_run_config(write(dir, "a.yaml", scenario("duraton_s: 3\n"))); });
  CHECK_THAT(msg, Catch::Contains("duraton_s: unknown key (did you mean 'duration_s'?); expected one of: "));
  msg = input_error_of([&] { app::load_run_config(write(dir, "b.yaml", scenario("physics: {dt: 0.001}\n"))); });
  CHECK_THAT(msg, Catch::Contains("(did you mean 'dt_s'?)"));
  msg = input_error_of([&] { app::load_run_config(write(dir, "c.yaml", scenario("")), {"locomotion.mpc.rate=40"}); });
  CHECK_THAT(msg, Catch::StartsWith("command line: --set locomotion.mpc.rate: unknown key 'rate' in locomotion.mpc (did you mean 'rate_hz'?)"));
  msg = input_error_of([&] { app::load_run_config(write(dir, "d.yaml", scenario("scenario: locomtion\n"))); });
  CHECK_THAT(msg, Catch::Contains("scenario: value 'locomtion'") && Catch::Contains("(did you mean 'locomotion'?)"));
  // Nothing is suggested for a word near no key.
  msg = input_error_of([&] { app::load_run_config(write(dir, "e.yaml", scenario("zzzzzz: 3\n"))); });
  CHECK_THAT(msg, !Catch::Contains("did you mean"));
  // Commands.
  auto [code, err] = run_quadsim(dir, "rn '" + (dir / "a.yaml").string() + "'");
  CHECK(code == 2);
  CHECK_THAT(err, Catch::StartsWith("quadsim: error: command line: unknown command 'rn' (did you mean 'run'?); expected one of: run, validate"));
  std::tie(code, err) = run_quadsim(dir, "valdate '" + (dir / "a.yaml").string() + "'");
  CHECK(code == 2);
  CHECK_THAT(err, Catch::Contains("(did you mean 'validate'?)"));
  std::tie(code, err) = run_quadsim(dir, "sweep agregate '" + dir.string() + "'");
  CHECK(code == 2);
  CHECK_THAT(err, Catch::Contains("unknown command 'agregate' (did you mean 'aggregate'?)"));
}

TEST_CASE("validate --set key=value CONFIG: the config is the config, not a second --set", "[bad-input][cli]") {
  const auto dir = test::scratch_dir("set_before_config");
  const std::string stand = (test::source_dir() / "configs/stand.yaml").string();
  auto [code, err] = run_quadsim(dir, "validate --set seed=1 '" + stand + "'");
  INFO(err);
  CHECK(code == 0);
  std::tie(code, err) = run_quadsim(dir, "validate --set seed=1 --set duration_s=2 '" + stand + "' --out '" + (dir / "o").string() + "'");
  CHECK(code == 0);
  // A bad value still blames --set.
  std::tie(code, err) = run_quadsim(dir, "validate --set seed=-1 '" + stand + "'");
  CHECK(code == 2);
  CHECK_THAT(err, Catch::Contains("command line: --set seed"));
}

TEST_CASE("robot YAML leg entries: a wrong one is quoted with the accepted form", "[bad-input][robot]") {
  const auto dir = test::scratch_dir("robot_leg_form");
  auto msg = input_error_of([&] {
    app::load_robot(write(dir, "two.yaml", laikago_robot_with({{"[FL_abduction, FL_hip, FL_knee]", "[FL_abduction, FL_hip]"}})));
  });
  CHECK_THAT(msg, Catch::Contains("legs.FL.joints: value [FL_abduction, FL_hip] has 2 names; expected 3") &&
                      Catch::Contains("FL: {joints: [FL_abduction, FL_hip, FL_knee], foot: FL_toe}"));
  msg = input_error_of([&] { app::load_robot(write(dir, "nofoot.yaml", laikago_robot_with({{", foot: RR_toe}", "}"}}))); });
  CHECK_THAT(msg, Catch::Contains("legs.RR.foot: missing") && Catch::Contains("RR: {joints: [RR_abduction, RR_hip, RR_knee], foot: RR_toe}"));
}

// Issue 24.6: the robot file's cross-field rules live in RobotConfig::check(), so a
// RobotConfig built or changed in code is refused by the Quadruped as its YAML is by load_robot.
TEST_CASE("a RobotConfig changed in code is refused by sim::Quadruped with load_robot's message", "[bad-input][robot]") {
  const auto dir = test::scratch_dir("robot_check_in_constructor");
  struct Case {
    const char* what;
    std::pair<std::string, std::string> yaml_edit;  // the same fault, written in the YAML
    void (*edit)(sim::RobotConfig&);
  };
  const Case cases[] = {
      {"a joint named by two legs", {"[FL_abduction, FL_hip", "[FR_abduction, FL_hip"},
       [](sim::RobotConfig& r) { r.legs[index(Leg::FL)].joints[0] = "FR_abduction"; }},
      {"two joint names", {"[RR_abduction, RR_hip, RR_knee]", "[RR_abduction, RR_hip]"},
       [](sim::RobotConfig& r) { r.legs[index(Leg::RR)].joints.pop_back(); }},
      {"limits lower above upper", {"position_limits_rad: []", "position_limits_rad: [-0.87, 1.05, 3.4, -1.3, -2.16, 0.0]"},
       [](sim::RobotConfig& r) { r.position_limits_rad = {-0.87, 1.05, 3.4, -1.3, -2.16, 0.0}; }},
      {"a missing nominal figure", {"  drop_height_m: 0.486", ""},
       [](sim::RobotConfig& r) { r.nominal.drop_height_m.reset(); }},
      {"the motor's two forms mixed", {"  coulomb_friction_Nm:", "  bus_voltage_V: 24.0\n  coulomb_friction_Nm:"},
       [](sim::RobotConfig& r) { r.motor->bus_voltage_V = 24.0; }},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const auto file = write(dir, "robot.yaml", laikago_robot_with({}));
    sim::RobotConfig robot = app::load_robot(file);
    const RobotDescription description = sim::load_urdf(robot.urdf.path);
    c.edit(robot);
    const std::string from_code = input_error_of([&] { sim::Quadruped(description, robot, sim::PhysicsOptions{}); });
    write(dir, "robot.yaml", laikago_robot_with({c.yaml_edit}));
    const std::string from_yaml = input_error_of([&] { app::load_robot(file); });
    CHECK_THAT(from_yaml, Catch::StartsWith(file.string() + ": "));
    CHECK(from_code == from_yaml);
  }
}

// Issue 24.6: the run config's cross-field rules live in RunConfig::check(), which
// app::prepare (validate, run, every Simulation) calls, not only the YAML loader.
TEST_CASE("a RunConfig changed in code is refused by app::prepare with load_run_config's message", "[bad-input][config]") {
  const auto dir = test::scratch_dir("run_check_in_prepare");
  struct Case {
    const char* what;
    std::string yaml;  // the same fault, written in the YAML
    void (*edit)(app::RunConfig&);
  };
  const Case cases[] = {
      {"log faster than physics", "physics: {dt_s: 0.01}\nlog: {rate_hz: 200}\n",
       [](app::RunConfig& c) {
         c.physics.dt_s = 0.01;
         c.log.rate_hz = 200.0;
       }},
      {"odd video width", "video: {width: 641}\n", [](app::RunConfig& c) { c.video.width = 641; }},
      {"contact hysteresis reversed", "sensors: {contact: {on_threshold_N: 10, off_threshold_N: 20}}\n",
       [](app::RunConfig& c) {
         c.sensors.contact.on_threshold_N = 10.0;
         c.sensors.contact.off_threshold_N = 20.0;
       }},
      {"a fault on a joint the robot lacks", "faults: [{t_s: 0, duration_s: 1, joint: FR_elbow, type: limp}]\n",
       [](app::RunConfig& c) {
         app::FaultConfig f;
         f.duration_s = 1.0;
         f.joint = "FR_elbow";
         f.type = app::FaultType::kLimp;
         c.faults.push_back(f);
       }},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const auto file = write(dir, "run.yaml", scenario("duration_s: 1\n"));
    app::RunConfig config = app::load_run_config(file);
    c.edit(config);
    const std::string from_code = input_error_of([&] { app::prepare(config, file); });
    write(dir, "run.yaml", scenario("duration_s: 1\n" + c.yaml));
    const std::string from_yaml = input_error_of([&] { app::load_run_config(file); });
    CHECK_THAT(from_yaml, Catch::StartsWith(file.string() + ": "));
    CHECK(from_code == from_yaml);
  }
}
