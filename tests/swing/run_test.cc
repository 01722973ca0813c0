// Whole swing_leg runs: the targets (1 mm analytic, 5 mm Bullet), the
// outcome of law (i), the misprints of eqs. 3.4 and 3.5, the harder cases,
// outputs and determinism. Every figure is printed with INFO.
#include <catch2/catch.hpp>

#include <cstdlib>

#include "swing_run.h"

using namespace quadsim;
using test::run_swing;

namespace {

// The targets, after the first cycle (the thesis reports ~10 mm).
constexpr double kAnalyticTarget_m = 1e-3;
constexpr double kBulletTarget_m = 5e-3;
// Measured 1.9e-5 m (analytic) and 1.1e-4 m (Bullet): a regression by 5x shows here,
// long before the targets are at risk.
constexpr double kAnalyticMeasuredBound_m = 1e-4;
constexpr double kBulletMeasuredBound_m = 5e-4;
// A diverging law leaves the circle within this time (measured 6-60 ms).
constexpr double kDivergesWithin_s = 0.1;

double num(const nlohmann::json& s, const char* key) { return s.at(key).get<double>(); }

std::string figures(const nlohmann::json& s) {
  std::ostringstream o;
  for (const char* k : {"foot_error_max_m", "foot_error_rms_m", "foot_error_max_whole_run_m", "torque_max_nm",
                        "saturated_steps", "near_singular_steps", "diverged", "diverged_at_s", "diverged_where"})
    o << k << " = " << s.at(k).dump() << "; ";
  return o.str();
}

}  // namespace

TEST_CASE("swing: law (ii) tracks within 1 mm on the analytic plant", "[swing][run]") {
  const auto r = run_swing("configs/swing_leg_analytic.yaml", "swing_analytic");
  INFO("configs/swing_leg_analytic.yaml: " << figures(r.summary));
  REQUIRE_FALSE(r.summary["diverged"].get<bool>());
  CHECK(num(r.summary, "foot_error_max_m") <= kAnalyticTarget_m);
  CHECK(num(r.summary, "foot_error_max_m") <= kAnalyticMeasuredBound_m);
  CHECK(num(r.summary, "foot_error_rms_m") <= num(r.summary, "foot_error_max_m"));
  CHECK(r.summary["near_singular_steps"].get<long>() == 0);
  CHECK(r.summary["saturated_steps"].get<long>() == 0);
}

TEST_CASE("swing: law (ii) tracks within 5 mm in Bullet", "[swing][run][bullet]") {
  const auto r = run_swing("configs/swing_leg.yaml", "swing_bullet");
  INFO("configs/swing_leg.yaml: " << figures(r.summary));
  REQUIRE_FALSE(r.summary["diverged"].get<bool>());
  CHECK(r.summary["plant"] == "bullet");
  CHECK(num(r.summary, "foot_error_max_m") <= kBulletTarget_m);
  CHECK(num(r.summary, "foot_error_max_m") <= kBulletMeasuredBound_m);
  CHECK(r.summary["near_singular_steps"].get<long>() == 0);
}

TEST_CASE("swing: the rod URDF in Bullet with the appendix model (ERRATA 7) tracks as well", "[swing][run][bullet]") {
  // The ERRATA-7 error sits in M11 with the abduction rate; the circle keeps q1 at 0.
  const auto r = run_swing("configs/swing_leg.yaml", "swing_rod",
                           {"swing_leg.inertia=rod", "swing_leg.urdf=../robots/thesis_leg/thesis_leg_rod.urdf"});
  INFO(figures(r.summary));
  CHECK(num(r.summary, "foot_error_max_m") <= kBulletMeasuredBound_m);
}

TEST_CASE("swing: law (i) regression: which forms diverge, and when", "[swing][run][law-i]") {
  struct Row {
    const char* error_space;
    const char* sign;
    const char* torque_limit;
    bool diverges;
  };
  // As the thesis applied it (joint errors through J^T) it diverges with either
  // sign, with or without torque limits; ref. [6]'s Cartesian form diverges only
  // with the printed sign.
  const Row rows[] = {
      {"joint", "printed", "[5, 5, 5]", true},      {"joint", "printed", "[1e3, 1e3, 1e3]", true},
      {"joint", "corrected", "[5, 5, 5]", true},    {"joint", "corrected", "[1e3, 1e3, 1e3]", true},
      {"cartesian", "printed", "[5, 5, 5]", true},  {"cartesian", "corrected", "[5, 5, 5]", false},
  };
  for (const Row& row : rows) {
    const auto r = run_swing("configs/swing_leg_jt.yaml", "swing_jt",
                             {std::string("swing_leg.jacobian_transpose.error_space=") + row.error_space,
                              std::string("swing_leg.feedback_sign=") + row.sign,
                              std::string("swing_leg.torque_limit_Nm=") + row.torque_limit});
    INFO("law (i), " << row.error_space << " errors, " << row.sign << " sign, limit " << row.torque_limit << ": "
                     << figures(r.summary));
    CHECK(r.summary["diverged"].get<bool>() == row.diverges);
    if (row.diverges) CHECK(num(r.summary, "diverged_at_s") < kDivergesWithin_s);
    else CHECK(num(r.summary, "foot_error_max_m") <= kAnalyticTarget_m);
  }
}

TEST_CASE("swing: the misprints of eqs. 3.4 and 3.5 (ERRATA 8, 9) break the proposed law", "[swing][run][errata]") {
  const auto good = run_swing("configs/swing_leg_analytic.yaml", "swing_misprint_ref");
  // Eq. 3.4 as printed: M (-Kp e - Kd e') is positive feedback.
  const auto sign = run_swing("configs/swing_leg_analytic.yaml", "swing_misprint_sign", {"swing_leg.feedback_sign=printed"});
  INFO("eq. 3.4 as printed: " << figures(sign.summary));
  CHECK(sign.summary["diverged"].get<bool>());
  CHECK(num(sign.summary, "diverged_at_s") < kDivergesWithin_s);
  // Eq. 3.5 as printed: x''_ref - J q'' (measured) instead of x''_ref - J' q'.
  const auto ff = run_swing("configs/swing_leg_analytic.yaml", "swing_misprint_ff", {"swing_leg.feedforward=printed"});
  INFO("eq. 3.5 as printed: " << figures(ff.summary));
  INFO("corrected: " << figures(good.summary));
  CHECK(num(ff.summary, "foot_error_max_whole_run_m") > 10.0 * num(good.summary, "foot_error_max_whole_run_m"));
  CHECK(ff.summary["diverged"].get<bool>());
}

TEST_CASE("swing: harder cases degrade gracefully (Bullet)", "[swing][run][bullet]") {
  // Measured: 0.5 s 0.27 mm, 0.25 s 2.5 mm (start transient saturates 5 N m and outlasts the
  // first cycle), 5 cm 0.28 mm. None diverges; all stay inside the Bullet target.
  for (const char* config : {"configs/swing_leg_fast.yaml", "configs/swing_leg_faster.yaml", "configs/swing_leg_large.yaml"}) {
    const auto r = run_swing(config, "swing_hard");
    INFO(config << ": " << figures(r.summary));
    CHECK_FALSE(r.summary["diverged"].get<bool>());
    CHECK(num(r.summary, "foot_error_max_m") <= kBulletTarget_m);
    CHECK(r.summary["saturated_steps"].get<long>() > 0);
  }
}

TEST_CASE("swing: a circle grazing the straight knee engages the singularity guard", "[swing][run]") {
  // Centre 0.43 m below, radius 5 cm: the bottom of the circle is 0.48 m away, the full reach.
  const auto r = run_swing("configs/swing_leg_analytic.yaml", "swing_singular",
                           {"swing_leg.reference.centre_m=[0, 0, -0.43]", "swing_leg.reference.radius_m=0.05"});
  INFO(figures(r.summary));
  CHECK_FALSE(r.summary["diverged"].get<bool>());
  CHECK(r.summary["near_singular_steps"].get<long>() > 0);
  // The damped inverse keeps the run bounded but gives up accuracy near the straight knee (measured 6.6 mm).
  constexpr double kNearSingularBound_m = 2e-2;
  CHECK(num(r.summary, "foot_error_max_m") < kNearSingularBound_m);
}

TEST_CASE("swing: log and summary carry the issue's channels and keys", "[swing][run]") {
  const auto r = run_swing("configs/swing_leg_analytic.yaml", "swing_outputs", {"duration_s=1.5", "log.rate_hz=100"});
  for (const char* key : {"foot_error_max_m", "foot_error_rms_m", "torque_max_nm", "diverged", "diverged_at_s",
                          "near_singular_steps", "git_revision", "config_path", "controller", "plant"})
    CHECK(r.summary.contains(key));
  const std::string log = test::read_text(r.out_dir / "log.csv");
  const std::string header = log.substr(0, log.find('\n'));
  for (const char* ch : {"time_s", "abduction_q_rad", "hip_qd_rps", "knee_tau_Nm", "knee_q_ref_rad", "hip_qd_ref_rps",
                         "foot_x_m", "foot_ref_z_m", "foot_error_m", "near_singular_bool"})
    CHECK_THAT(header, Catch::Contains(ch));
  // 100 Hz for 1.5 s: 150 rows (the states t = 0 .. 1.49 s a control was computed from) plus the header.
  CHECK(std::count(log.begin(), log.end(), '\n') == 151);
  // The resolved config is a valid config (no robot YAML needed for this scenario).
  const app::RunConfig again = app::load_run_config(r.out_dir / "config.resolved.yaml");
  CHECK(again.scenario == app::ScenarioKind::kSwingLeg);
  CHECK(again.duration_s == 1.5);
}

TEST_CASE("swing: two identical runs give bit-identical logs, on both plants", "[swing][run][determinism]") {
  for (const char* config : {"configs/swing_leg_analytic.yaml", "configs/swing_leg.yaml"}) {
    const auto a = run_swing(config, "swing_det_a", {"duration_s=1"});
    const auto b = run_swing(config, "swing_det_b", {"duration_s=1"});
    const std::string la = test::read_text(a.out_dir / "log.csv");
    INFO(config);
    REQUIRE(la.size() > 10000);
    CHECK(la == test::read_text(b.out_dir / "log.csv"));
  }
}

TEST_CASE("swing: the run writes the plots of Figs. 3.17-3.28 with /usr/bin/python3", "[swing][run][plots]") {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0) {
    WARN("skipped: /usr/bin/python3 has no matplotlib");
    return;
  }
  const auto r = run_swing("configs/swing_leg_analytic.yaml", "swing_plots", {"duration_s=1.2", "swing_leg.plots=true"});
  CHECK(r.summary["plots_error"] == "");
  for (const char* png : {"fig3_17_q_ref.png", "fig3_18_qd_ref.png", "fig3_20_q1.png", "fig3_21_q2.png",
                          "fig3_22_q3.png", "fig3_23_qd1.png", "fig3_24_qd2.png", "fig3_25_qd3.png",
                          "fig3_26_torques.png", "fig3_28_foot_path_xz.png", "foot_error.png"}) {
    INFO(png);
    CHECK(std::filesystem::file_size(r.out_dir / png) > 1000);
  }
  // Figs. 3.15 / 3.27: the rendered leg and its foot path.
  CHECK(r.summary["figure_error"] == "");
  CHECK(std::filesystem::file_size(r.out_dir / "leg_foot_path.png") > 1000);
}
