// Bad input to the swing_leg scenario: one InputError line naming the file,
// the key, the value and what was expected; nothing is written.
#include <catch2/catch.hpp>

#include "app/scenarios/scenario.h"
#include "app/simulation/simulation_impl.h"
#include "core/input_error.h"
#include "swing_run.h"

using namespace quadsim;

namespace {

std::filesystem::path write_config(const std::string& name, const std::string& swing_section) {
  const auto dir = test::scratch_dir("swing_bad_" + name);
  const auto p = dir / "run.yaml";
  std::ofstream(p) << "scenario: swing_leg\nduration_s: 1\nswing_leg:\n  plots: false\n" << swing_section;
  return p;
}

// Loads and runs the config; returns the InputError's message.
std::string error_of(const std::filesystem::path& config) {
  try {
    const app::RunConfig c = app::load_run_config(config);
    app::RunOptions o;
    o.config_path = config;
    o.out_dir = config.parent_path() / "out";
    o.progress = false;
    app::run_scenario(c, o);
  } catch (const InputError& e) {
    const std::string msg = e.what();
    CHECK(msg.find('\n') == std::string::npos);
    CHECK_FALSE(std::filesystem::exists(config.parent_path() / "out"));
    return msg;
  }
  FAIL("expected an InputError");
  return {};
}

}  // namespace

TEST_CASE("swing: an unknown plant is an input error", "[swing][bad-input]") {
  const auto f = write_config("plant", "  plant: mujoco\n");
  const std::string msg = error_of(f);
  CHECK_THAT(msg, Catch::Contains(f.string()) && Catch::Contains("swing_leg.plant") && Catch::Contains("'mujoco'") &&
                      Catch::Contains("analytic, bullet"));
}

TEST_CASE("swing: a negative radius is an input error", "[swing][bad-input]") {
  const auto f = write_config("radius", "  reference:\n    radius_m: -0.01\n");
  const std::string msg = error_of(f);
  CHECK_THAT(msg, Catch::Contains(f.string()) && Catch::Contains("swing_leg.reference.radius_m") &&
                      Catch::Contains("'-0.01'") && Catch::Contains(">= 0"));
}

TEST_CASE("swing: an unreachable circle is an input error", "[swing][bad-input]") {
  // The leg reaches 0.48 m from the abduction joint; this circle's bottom is 0.6 m away.
  const auto f = write_config("reach", "  reference:\n    centre_m: [0.0, 0.0, -0.46]\n    radius_m: 0.14\n");
  const std::string msg = error_of(f);
  INFO(msg);
  CHECK_THAT(msg, Catch::Contains(f.string()) && Catch::Contains("swing_leg.reference") &&
                      Catch::Contains("(0, 0, -0.46)") && Catch::Contains("radius_m 0.14") &&
                      Catch::Contains("cannot follow"));
}

TEST_CASE("swing: the Bullet plant needs a URDF with the named joints and foot", "[swing][bad-input]") {
  const std::string urdf = (test::source_dir() / "robots/thesis_leg/thesis_leg_isotropic.urdf").string();
  CHECK_THAT(error_of(write_config("no_urdf", "  plant: bullet\n")), Catch::Contains("swing_leg.urdf") && Catch::Contains("missing"));
  CHECK_THAT(error_of(write_config("missing_urdf", "  plant: bullet\n  urdf: nope.urdf\n")), Catch::Contains("nope.urdf"));
  CHECK_THAT(error_of(write_config("joint", "  plant: bullet\n  urdf: " + urdf + "\n  joints: [joint1, jointX, joint3]\n")),
             Catch::Contains("swing_leg.joints[1]") && Catch::Contains("'jointX'"));
  CHECK_THAT(error_of(write_config("foot", "  plant: bullet\n  urdf: " + urdf + "\n  foot_link: toe\n")),
             Catch::Contains("swing_leg.foot_link") && Catch::Contains("'toe'"));
}

TEST_CASE("swing: unknown keys and bad choices in swing_leg are input errors", "[swing][bad-input]") {
  CHECK_THAT(error_of(write_config("key", "  radius_m: 0.02\n")),
             Catch::Contains("swing_leg.radius_m") && Catch::Contains("unknown key"));
  CHECK_THAT(error_of(write_config("controller", "  controller: pid\n")),
             Catch::Contains("swing_leg.controller") && Catch::Contains("'pid'") && Catch::Contains("proposed, jacobian_transpose"));
  CHECK_THAT(error_of(write_config("limit", "  torque_limit_Nm: [5, 0, 5]\n")),
             Catch::Contains("swing_leg.torque_limit_Nm[1]") && Catch::Contains("'0'"));
}

TEST_CASE("swing: quadsim validate checks a swing config without running it", "[swing][bad-input]") {
  const auto config = test::source_dir() / "configs/swing_leg.yaml";
  const std::string line = app::prepare(app::load_run_config(config), config)->describe();
  CHECK_THAT(line, Catch::Contains("law (ii)") && Catch::Contains("bullet plant"));
}

namespace {

// The message of the InputError that reading the config alone throws ("" when it reads).
std::string read_error_of(const std::filesystem::path& config, const std::vector<std::string>& overrides = {}) {
  try {
    app::load_run_config(config, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("swing: the section's rules across keys are refused when the config is read, before any scenario is built",
          "[swing][bad-input][check]") {
  // Before SwingLegConfig::check, only building the scenario found these: load_run_config read them.
  const auto reach = write_config("read_reach", "  reference:\n    centre_m: [0.0, 0.0, -0.46]\n    radius_m: 0.14\n");
  CHECK_THAT(read_error_of(reach), Catch::Contains(reach.string() + ": swing_leg.reference: circle centre_m (0, 0, -0.46)") &&
                                       Catch::Contains("cannot follow"));
  const auto no_urdf = write_config("read_no_urdf", "  plant: bullet\n");
  CHECK_THAT(read_error_of(no_urdf), Catch::Contains(no_urdf.string() + ": swing_leg.urdf: missing"));
  const std::string urdf = (test::source_dir() / "robots/thesis_leg/thesis_leg_isotropic.urdf").string();
  const auto two = write_config("read_two_joints", "  plant: bullet\n  urdf: " + urdf + "\n  joints: [joint1, joint2]\n");
  CHECK_THAT(read_error_of(two), Catch::Contains("swing_leg.joints: has 2 names; expected 3"));
  // A key --set wrote is blamed on the command line.
  const auto fine = write_config("read_fine", "");
  CHECK(read_error_of(fine).empty());
  CHECK_THAT(read_error_of(fine, {"swing_leg.reference=" + std::string("{centre_m: [0, 0, -0.46], radius_m: 0.14}")}),
             Catch::StartsWith("command line: --set swing_leg.reference: circle"));
}

TEST_CASE("swing: the law's keys are swing::SwingParams' own: the controller's defaults, read straight in",
          "[swing][config]") {
  const app::SwingLegConfig defaults;
  const swing::SwingParams law;
  CHECK(defaults.law.law == law.law);
  CHECK(defaults.law.proposed.kp_per_s2 == law.proposed.kp_per_s2);  // Table 3.4
  CHECK(defaults.law.proposed.kd_per_s == law.proposed.kd_per_s);
  CHECK(defaults.law.jacobian_transpose.kp_N_per_m == law.jacobian_transpose.kp_N_per_m);
  CHECK(defaults.law.options.singular_sigma_m == law.options.singular_sigma_m);
  CHECK(defaults.law.options.torque_limit_Nm == Vec3::Constant(app::kSwingLegTorqueLimit_Nm));  // the experiment's own
  CHECK(defaults.reference.circle.centre_0 == swing::CircleParams{}.centre_0);
  const auto f = write_config("law_keys", "  controller: jacobian_transpose\n  feedforward: printed\n"
                                          "  gains: {kp_per_s2: [1, 2, 3]}\n  jacobian_transpose: {error_space: cartesian}\n"
                                          "  torque_limit_Nm: [7, 8, 9]\n  reference: {centre_m: [0, 0, -0.41]}\n");
  const app::SwingLegConfig c = app::load_run_config(f).swing_leg;
  CHECK(c.law.law == swing::SwingLaw::kJacobianTranspose);
  CHECK(c.law.options.feedforward == swing::Feedforward::kPrinted);
  CHECK(c.law.proposed.kp_per_s2 == Vec3(1.0, 2.0, 3.0));
  CHECK(c.law.jacobian_transpose.error_space == swing::ErrorSpace::kCartesian);
  CHECK(c.law.options.torque_limit_Nm == Vec3(7.0, 8.0, 9.0));
  CHECK(c.reference.circle.centre_0 == Vec3(0.0, 0.0, -0.41));
}
