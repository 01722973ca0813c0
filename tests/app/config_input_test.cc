// Config input edge cases of issues 13 and 14.1 that need the loaded values:
// --set reaches one list element (and only it, aliases included), integers
// keep their full range, step counts are bounded. The error messages of the
// same classes are in cli_parity_test.cc, through the real binary.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "app/config/config_io.h"
#include "app/config/run_config.h"
#include "app/scenarios/scenario.h"
#include "controllers/mpc/mpc_types.h"
#include "core/input_error.h"
#include "input_error_of.h"
#include "test_paths.h"

using namespace quadsim;

using quadsim::test::input_error_of;

namespace {

const std::filesystem::path kConfigs = test::source_dir() / "configs";

std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const auto p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

const std::string kRobot = "robot: " + (test::source_dir() / "robots/laikago/laikago.yaml").string() + "\n";

}  // namespace

TEST_CASE("set: a list index sets that element only", "[config][set]") {
  const app::RunConfig base = app::load_run_config(kConfigs / "trot.yaml");
  const app::RunConfig rc = app::load_run_config(kConfigs / "trot.yaml", {"locomotion.commands[1].vx_mps=0.8"});
  REQUIRE(rc.locomotion.commands.size() == base.locomotion.commands.size());
  CHECK(rc.locomotion.commands[1].vx_mps == 0.8);
  CHECK(rc.locomotion.commands[1].t_s == base.locomotion.commands[1].t_s);
  CHECK(rc.locomotion.commands[0].vx_mps == base.locomotion.commands[0].vx_mps);

  const app::RunConfig push = app::load_run_config(kConfigs / "push.yaml", {"locomotion.pushes[0].force_N=[0,150,0]"});
  REQUIRE(push.locomotion.pushes.size() == 1);
  CHECK(push.locomotion.pushes[0].force_N == Vec3(0.0, 150.0, 0.0));
  CHECK(push.locomotion.pushes[0].t_s == 5.0);
  // Two indices on one path: an element of a list inside a list item.
  const app::RunConfig z = app::load_run_config(kConfigs / "push.yaml", {"locomotion.pushes[0].force_N[2]=-20"});
  CHECK(z.locomotion.pushes[0].force_N == Vec3(0.0, 100.0, -20.0));
}

TEST_CASE("set: key syntax, nested indices", "[config][set]") {
  // The scenario schema has no list of lists; the tree edit is generic, checked on plain YAML.
  YAML::Node root = YAML::Load("a: [[1, 2], [3, 4]]\nb: {c: 5}\n");
  const config::Override o = config::parse_override("a[1][0]=30");
  REQUIRE(o.steps.size() == 3);
  CHECK(config::key_path(o) == "a[1][0]");
  config::write_override(root, "t.yaml", o);
  CHECK(root["a"][1][0].as<int>() == 30);
  CHECK(root["a"][1][1].as<int>() == 4);
  CHECK(root["a"][0][0].as<int>() == 1);
  const std::string msg = input_error_of([&] { config::write_override(root, "t.yaml", config::parse_override("a[0][2]=1")); });
  CHECK_THAT(msg, Catch::StartsWith("command line: --set a[0][2]: ") && Catch::Contains("index 2 is past the end of a[0]") &&
                      Catch::Contains("2 items"));
  for (const char* bad : {"a[=1", "a[-1]=1", "a]=1", "a.=1", ".a=1", "a..b=1", "a[0]b=1", "a[99999999999999999999999]=1"})
    CHECK_THAT(input_error_of([&] { config::parse_override(bad); }), Catch::StartsWith("command line: --set "));
}

TEST_CASE("set: through a YAML alias only the place named changes", "[config][set]") {
  const auto dir = test::scratch_dir("set_alias");
  const auto file = write(dir, "alias.yaml", kRobot + "stand:\n  kp_Nm_per_rad: &gains [200, 200, 200]\n  kd_Nms_per_rad: *gains\n");
  const app::RunConfig one = app::load_run_config(file, {"stand.kp_Nm_per_rad[0]=300"});
  CHECK(*one.stand.kp_Nm_per_rad == Vec3(300.0, 200.0, 200.0));
  CHECK(*one.stand.kd_Nms_per_rad == Vec3(200.0, 200.0, 200.0));
  const app::RunConfig whole = app::load_run_config(file, {"stand.kd_Nms_per_rad=[1,2,3]"});
  CHECK(*whole.stand.kp_Nm_per_rad == Vec3(200.0, 200.0, 200.0));
  CHECK(*whole.stand.kd_Nms_per_rad == Vec3(1.0, 2.0, 2.0 + 1.0));
  // An aliased mapping: a list item shared by two places.
  const auto pushes = write(dir, "pushes.yaml", kRobot + "scenario: locomotion\nlocomotion:\n  pushes:\n"
                                                "    - &p {t_s: 1.0, duration_s: 0.1, force_N: [0, 100, 0]}\n    - *p\n");
  const app::RunConfig p = app::load_run_config(pushes, {"locomotion.pushes[1].t_s=2.0"});
  REQUIRE(p.locomotion.pushes.size() == 2);
  CHECK(p.locomotion.pushes[0].t_s == 1.0);
  CHECK(p.locomotion.pushes[1].t_s == 2.0);
}

TEST_CASE("set: aliases that expand without bound are refused", "[config][set]") {
  const auto dir = test::scratch_dir("set_laughs");
  // Ten levels of ten aliases each: 10^10 nodes once expanded.
  std::string laughs = "l0: &l0 [0]\n";
  for (int level = 1; level <= 10; ++level) {
    laughs += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) laughs += std::string(k ? ", " : "") + "*l" + std::to_string(level - 1);
    laughs += "]\n";
  }
  const auto file = write(dir, "laughs.yaml", kRobot + laughs);
  const std::string msg = input_error_of([&] { app::load_run_config(file, {"seed=1"}); });
  CHECK_THAT(msg, Catch::Contains("laughs.yaml") && Catch::Contains("aliases (*name) expand to more than"));
}

TEST_CASE("integers: the whole range of their type, nothing past it", "[config][integers]") {
  const auto stand = kConfigs / "stand.yaml";
  CHECK(app::load_run_config(stand, {"seed=4294967295"}).seed == 4294967295u);
  CHECK(app::load_run_config(stand, {"seed=3000000000"}).seed == 3000000000u);
  CHECK(app::load_run_config(stand, {"physics.solver_iterations=2147483647"}).physics.solver_iterations == 2147483647);
  for (const char* bad : {"seed=4294967296", "seed=4294967297", "seed=-1", "seed=99999999999999999999",
                          "physics.solver_iterations=4294967296", "physics.solver_iterations=2147483648",
                          "physics.solver_iterations=-4294967295", "physics.solver_iterations=1.5"}) {
    INFO(bad);
    const std::string msg = input_error_of([&] { app::load_run_config(stand, {bad}); });
    CHECK_THAT(msg, Catch::StartsWith("command line: --set ") && Catch::Contains("expected an integer"));
  }
}

TEST_CASE("step counts: at least one, at most 2^53", "[config][duration]") {
  constexpr double kDt_s = 0.001;
  CHECK(app::step_count(10.0, kDt_s, "f", "k") == 10000);
  CHECK(app::step_count(0.0005, kDt_s, "f", "k") == 1);  // rounds up to one step, as the scenarios' lround
  CHECK(app::step_count(static_cast<double>(app::kMaxSteps) * kDt_s, kDt_s, "f", "k") == app::kMaxSteps);
  for (double bad : {0.0, -1.0, 1e-9, 0.0004, 1e17, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    INFO(bad);
    const std::string msg = input_error_of([&] { app::step_count(bad, kDt_s, "f", "k"); });
    CHECK_THAT(msg, Catch::StartsWith("f: k: value "));
    CHECK_THAT(msg, !Catch::Contains("0.000000"));  // small numbers print readably
  }
  CHECK(config::number_text(0.0005) == "0.0005");
  CHECK(config::number_text(1e-9) == "1e-09");
  CHECK(config::number_text(0.1) == "0.1");
}

TEST_CASE("UTF-8 checks", "[config][utf8]") {
  CHECK(config::utf8_problem("plain/path.yaml").empty());
  CHECK(config::utf8_problem("caf\xc3\xa9/\xe2\x82\xac/\xf0\x9f\x90\x95").empty());
  CHECK(config::utf8_problem("a\xff") == "byte 0xff at offset 1");
  CHECK(config::utf8_problem("\xc3") == "byte 0xc3 at offset 0");           // truncated sequence
  CHECK(config::utf8_problem("\xc0\xaf") == "byte 0xc0 at offset 0");       // overlong '/'
  CHECK(config::utf8_problem("\xed\xa0\x80") == "byte 0xed at offset 0");   // a surrogate
  CHECK(config::printable("o\xfeut") == "o\\xfeut");
}

namespace {

// Sets each field MpcParams::visit lists to every bound its range accepts (an
// open bound: the nearest number inside) and records what mpc::validate refuses.
class BoundaryProbe {
 public:
  explicit BoundaryProbe(mpc::MpcParams& p) : p_(p) {}

  // The trailing doc string of each v(...) (core/schema.h) is nothing to the probe.
  void operator()(const char* key, double& x, config::Range r, const char* = "") { probe(key, x, r, [](double b) { return b; }); }
  void operator()(const char* key, int& x, config::Range r, const char* = "") {
    probe(key, x, r, [](double b) { return static_cast<int>(b); });
  }
  template <int R, int C>
  void operator()(const char* key, Eigen::Matrix<double, R, C>& x, config::Range r, const char* = "") {
    probe(key, x, r, [](double b) { return Eigen::Matrix<double, R, C>::Constant(b).eval(); });
  }
  // Fields without a numeric range (names): nothing to probe.
  template <typename T, typename... Constraint>
  void operator()(const char*, T&, const Constraint&...) {}

  std::vector<std::string> refused;
  int probed = 0;

 private:
  template <typename T, typename Make>
  void probe(const char* key, T& field, config::Range r, Make make) {
    // An unbounded side is probed far out: a range of "> 0" must hold for large values too.
    constexpr double kFar = 1e6;
    const double lo = std::isfinite(r.lo) ? (r.lo_open ? std::nextafter(r.lo, r.hi) : r.lo) : -kFar;
    const double hi = std::isfinite(r.hi) ? (r.hi_open ? std::nextafter(r.hi, r.lo) : r.hi) : kFar;
    for (double b : {lo, hi}) {
      if constexpr (std::is_same_v<T, int>) b = b == lo ? std::ceil(b) : std::floor(b);
      if (!r.contains(b)) continue;
      const T saved = field;
      field = make(b);
      ++probed;
      try {
        mpc::validate(p_);
      } catch (const std::invalid_argument& e) {
        refused.push_back(std::string(key) + " = " + config::number_text(b) + ": " + e.what());
      }
      field = saved;
    }
  }

  mpc::MpcParams& p_;
};

}  // namespace

// Issue 22.15: force_weight 0 passed the config and then mpc::validate, as an internal error.
TEST_CASE("every MpcParams field at the bounds of its config range passes mpc::validate", "[config][mpc]") {
  // A robot's body and bounds (any valid one: the probe is of the config's fields).
  constexpr double kBodyMass_kg = 20.0, kBodyInertia_kgm2 = 0.2, kFzMinWeights = 0.1, kFzMaxWeights = 10.0;
  mpc::MpcParams p = mpc::with_robot_body(mpc::MpcParams{}, kBodyMass_kg, kBodyInertia_kgm2 * Mat3::Identity(), kFzMinWeights, kFzMaxWeights);
  REQUIRE_NOTHROW(mpc::validate(p));
  BoundaryProbe probe(p);
  p.visit(probe);
  CHECK(probe.probed >= 12);  // horizon_steps, dt_s, state_weights, force_weight, tol, max_iter, wall_time_budget_s
  INFO("accepted by the config, refused by mpc::validate:");
  for (const std::string& r : probe.refused) INFO(r);
  CHECK(probe.refused == std::vector<std::string>{});
  // And so a config with force_weight 0 is refused at load, naming the key.
  const std::string msg = input_error_of(
      [&] { app::load_run_config(kConfigs / "trot.yaml", {"locomotion.mpc.force_weight=0"}); });
  CHECK_THAT(msg, Catch::StartsWith("command line: --set locomotion.mpc.force_weight: value '0', expected a number > 0"));
}

// Issue 22.15: the MPC's friction follows the ground's; a frictionless ground left it 0 for mpc::validate.
TEST_CASE("a frictionless ground without locomotion.mpc.mu is refused before the first step", "[config][mpc]") {
  const std::filesystem::path trot = kConfigs / "trot.yaml";
  const std::string msg = input_error_of([&] { app::prepare(app::load_run_config(trot, {"terrain.friction=0"}), trot); });
  CHECK_THAT(msg, Catch::Contains("locomotion.mpc.mu") && Catch::Contains("is 0") && Catch::Contains("expected locomotion.mpc.mu in [0.01, 2]"));
  // With the MPC's mu set it is a valid (if slippery) run.
  CHECK_NOTHROW(app::prepare(app::load_run_config(trot, {"terrain.friction=0", "locomotion.mpc.mu=0.3"}), trot));
}

// Issue 22.16: the bomb was expanded to 10^6 nodes before --set refused it (20 s, 0.5 GB).
TEST_CASE("aliases that expand past the node limit are refused at once, with or without --set", "[config][set]") {
  const auto dir = test::scratch_dir("laughs_at_once");
  std::string laughs = "l0: &l0 [0]\n";
  for (int level = 1; level <= 10; ++level) {
    laughs += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) laughs += std::string(k ? ", " : "") + "*l" + std::to_string(level - 1);
    laughs += "]\n";
  }
  const auto file = write(dir, "laughs.yaml", kRobot + laughs);
  // Quick against the 20 s the expansion took: a parse of a 1 kB file.
  constexpr double kMaxRefusal_s = 1.0;
  for (const std::vector<std::string>& overrides : {std::vector<std::string>{"seed=1"}, std::vector<std::string>{}}) {
    const auto start = std::chrono::steady_clock::now();
    const std::string msg = input_error_of([&] { app::load_run_config(file, overrides); });
    const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK_THAT(msg, Catch::StartsWith(file.string() + ": line ") &&
                        Catch::Contains("aliases (*name) expand to more than " + std::to_string(config::kMaxYamlNodes) + " nodes"));
    CHECK(elapsed_s < kMaxRefusal_s);
  }
  // Aliases within the limit still read (and --set through them: "set: through a YAML alias" above).
  const auto small = write(dir, "small.yaml", kRobot + "stand:\n  kp_Nm_per_rad: &g [1, 2, 3]\n  kd_Nms_per_rad: *g\n");
  CHECK(*app::load_run_config(small, {"seed=1"}).stand.kd_Nms_per_rad == Vec3(1.0, 2.0, 3.0));
}
