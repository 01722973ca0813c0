// `bench mpc` times the problems the locomotion loop solves: recorded from a
// run of the loop on the robot model, and solved again in the loop's order
// they return what the loop's MPC returned, bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/config/run_config.h"
#include "app/scenarios/mpc_recording.h"
#include "app/simulation/simulation_impl.h"
#include "controllers/mpc/mpc_benchmark.h"
#include "quadsim/simulation.h"
#include "test_paths.h"

using namespace quadsim;

namespace {

// configs/trot.yaml stands for 1 s (40 plans at 40 Hz), then trots.
constexpr double kTrotFrom_s = 1.0;
constexpr std::size_t kStandPlans = 40;
constexpr int kTrotPlans = 12;

// The torques of every step, as a Simulation's observer sees them.
class Torques final : public quadsim::Observer {
 public:
  bool on_step(const quadsim::State& truth, const quadsim::MotionCommand&) override {
    tau.push_back(truth.tau);
    return false;
  }
  std::vector<quadsim::Vector12> tau;
};

}  // namespace

TEST_CASE("bench mpc's problems are the trot loop's: replayed in order they solve to the loop's results bit for bit", "[locomotion][mpc][bench]") {
  const std::filesystem::path trot = test::source_dir() / "configs/trot.yaml";
  const app::RunConfig config = app::load_run_config(trot, {});
  app::UserParts user;
  const auto seen = std::make_shared<Torques>();
  user.observers.push_back(seen);
  const mpc::MpcRecording rec = app::record_mpc_problems(config, trot, kTrotFrom_s, kTrotPlans, user);

  // The stand's plans bring the warm start to the trot's first; the trot's are timed.
  REQUIRE(rec.first_timed == kStandPlans);
  REQUIRE(rec.inputs.size() == kStandPlans + kTrotPlans);
  CHECK(rec.t_s[rec.first_timed] == Approx(kTrotFrom_s));
  CHECK(rec.robot == "laikago");
  int stance_changes = 0;  // the trot's contact plans alternate the diagonal pairs
  for (std::size_t i = rec.first_timed + 1; i < rec.inputs.size(); ++i)
    stance_changes += rec.inputs[i].contact.front() != rec.inputs[i - 1].contact.front();
  CHECK(stance_changes >= 2);

  // Solved again on a fresh MPC in the loop's order: every result is the loop's.
  const std::vector<mpc::MpcResult> replay = mpc::solve_in_sequence(rec.params, rec.inputs);
  for (std::size_t i = 0; i < replay.size(); ++i) {
    INFO("problem " << i << " at t " << rec.t_s[i] << " s: " << replay[i].iterations << " vs the loop's "
                    << rec.loop_results[i].iterations << " iterations");
    CHECK(mpc::same_solution(replay[i], rec.loop_results[i]));
  }
  CHECK(mpc::run_mpc_benchmark(rec, rec.params, 1).matches_loop);

  // The recorded run is the plain run: a Simulation of the same config applies the same torques, step by step.
  quadsim::SimulationOptions o;
  quadsim::Simulation sim(trot, o);
  const auto plain = std::make_shared<Torques>();
  sim.add_observer(plain);
  REQUIRE(sim.step(static_cast<long>(seen->tau.size())));
  REQUIRE(plain->tau.size() == seen->tau.size());
  bool same_torques = true;
  for (std::size_t k = 0; k < seen->tau.size(); ++k) same_torques = same_torques && plain->tau[k] == seen->tau[k];
  CHECK(same_torques);
  // And its MPC's body is the robot model's, as the run reports it.
  const quadsim::Value summary = sim.finish();
  CHECK(rec.params.mass_kg == summary["mpc_mass_kg"].as_number());
  CHECK(rec.params.mu == summary["mpc_mu"].as_number());
}

TEST_CASE("bench mpc's problems for the A1 carry the A1 model's mass, not the Laikago's", "[locomotion][mpc][bench]") {
  const std::filesystem::path trot = test::source_dir() / "configs/trot.yaml";
  const std::filesystem::path a1 = test::source_dir() / "robots/a1/a1.yaml";
  const app::RunConfig config = app::load_run_config(trot, {"robot=" + a1.string()});
  const mpc::MpcRecording rec = app::record_mpc_problems(config, trot, kTrotFrom_s, 2);
  // robots/a1's URDF: 12.453 kg in all (tests/locomotion/robots_test.cc pins it too).
  constexpr double kA1Mass_kg = 12.453, kMassTol_kg = 0.001;
  CHECK(std::abs(rec.params.mass_kg - kA1Mass_kg) <= kMassTol_kg);
  CHECK(rec.robot == "a1");
  CHECK(rec.params.fz_max_N == 10.0 * rec.params.mass_kg * kGravity);
}

TEST_CASE("bench mpc refuses to record from an asynchronous MPC, naming the key", "[locomotion][mpc][bench]") {
  const std::filesystem::path trot = test::source_dir() / "configs/trot.yaml";
  const app::RunConfig config = app::load_run_config(trot, {"locomotion.mpc.async=true"});
  CHECK_THROWS_WITH(app::record_mpc_problems(config, trot, kTrotFrom_s, 1), Catch::Contains("locomotion.mpc.async"));
}
