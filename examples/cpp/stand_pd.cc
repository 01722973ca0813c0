// A joint PD stand controller of one's own, written against quadsim's public
// API only and built outside its tree: the Laikago is dropped as configs/stand.yaml
// drops it and held at its standing pose by tau = kp (q_stand - q) - kd qd.
//
//   stand_pd [CONFIG [OUT_DIR]]   (defaults: the installed configs/stand.yaml, out/stand_pd)
//
// Prints the run's mean base height and largest tilt; exits 1 if the robot
// fell or its height is off the nominal by more than kHeightTolerance_m, 2 on bad input.
#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>

#include <quadsim/simulation.h>

namespace {

// Thesis Table 3.1, the gains of the built-in stand (robots/laikago/laikago.yaml,
// nominal.stand_kp_Nm_per_rad / stand_kd_Nms_per_rad), per joint of a leg:
// abduction, hip, knee.
constexpr std::array<double, 3> kKp_Nm_per_rad = {220.0, 220.0, 220.0};
constexpr std::array<double, 3> kKd_Nms_per_rad = {1.0, 2.0, 2.0};
constexpr double kDuration_s = 3.0;
// The base origin's height, the run's mean after the config's settle time
// (evaluation.settle_s): what the built-in stand holds at these gains
// (`quadsim run configs/stand.yaml --duration 3`: 0.4795 m, from a 0.486 m drop).
constexpr double kNominalHeight_m = 0.48;
// 1 cm: ten times the stand's sag after settling, a small fraction of a crouch or a fall.
constexpr double kHeightTolerance_m = 0.01;

class StandPd : public quadsim::Controller {
 public:
  // The robot's standing pose, known once the simulation is built (Simulation::robot()).
  void set_standing_pose(const quadsim::Vector12& q_stand) { q_stand_ = q_stand; }

  quadsim::Vector12 compute(const quadsim::State& state, const quadsim::MotionCommand&) override {
    quadsim::Vector12 tau;
    for (int j = 0; j < quadsim::kJointCount; ++j) {
      const int k = j % 3;  // the joint within its leg
      tau[j] = kKp_Nm_per_rad[k] * (q_stand_[j] - state.q[j]) - kKd_Nms_per_rad[k] * state.qd[j];
    }
    return tau;
  }

 private:
  quadsim::Vector12 q_stand_ = quadsim::Vector12::Zero();
};

}  // namespace

int main(int argc, char** argv) {
  const char* config = argc > 1 ? argv[1] : QUADSIM_STAND_CONFIG;
  const char* out = argc > 2 ? argv[2] : "out/stand_pd";
  try {
    const auto controller = std::make_shared<StandPd>();
    quadsim::Simulation sim(config, {.set = {"duration_s=" + std::to_string(kDuration_s)}, .out = out, .controller = controller});
    controller->set_standing_pose(sim.robot().standing_q);
    const quadsim::Value summary = sim.run();
    const bool fell = summary["fell"].as_bool();
    const double height_m = summary["base_height_mean_m"].is_null() ? NAN : summary["base_height_mean_m"].as_number();
    const double tilt_rad = summary["max_tilt_rad"].as_number();
    std::printf("stand_pd: %s, %.1f s: base_height_mean_m %.4f (nominal %.3f +- %.3f), max_tilt_rad %.4f, %s\n", config,
                sim.time(), height_m, kNominalHeight_m, kHeightTolerance_m, tilt_rad, fell ? "fell" : "standing");
    if (fell || !(std::abs(height_m - kNominalHeight_m) <= kHeightTolerance_m)) {
      std::fprintf(stderr, "stand_pd: the robot %s\n", fell ? "fell" : "is not at its nominal height");
      return 1;
    }
    std::printf("stand_pd: outputs in %s\n", out);
    return 0;
  } catch (const quadsim::InputError& e) {
    std::fprintf(stderr, "stand_pd: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stand_pd: %s\n", e.what());
    return 1;
  }
}
