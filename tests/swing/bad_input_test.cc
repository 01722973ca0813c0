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
