// The simulation loop (app/plant/simulate.h) on a counting plant: what it reads from
// the plant per step, and that a divergence found before a step stops it there.
#include <catch2/catch.hpp>

#include <optional>
#include <span>
#include <string>

#include "app/plant/simulate.h"

using namespace quadsim;

namespace {

struct CountState {
  double time_s = 0.0;
};
struct CountOutput {
  double torques = 0.0;
};

// A plant that counts its truth reads (the costly part of a real plant: Bullet's link poses and contacts).
struct CountingPlant {
  static constexpr double kDt_s = 0.001;
  CountState state() const {
    ++state_reads;
    return {static_cast<double>(steps) * kDt_s};
  }
  std::optional<std::string> divergence(const CountState& s) const {
    if (diverge_at_step >= 0 && s.time_s >= diverge_at_step * kDt_s - 0.5 * kDt_s) return "at the chosen step";
    return std::nullopt;
  }
  CountState sense(const CountState& truth) { return truth; }
  void step(double) { ++steps; }
  mutable long state_reads = 0;
  long steps = 0;
  long diverge_at_step = -1;
};
struct NoCommand {
  int at(double) const { return 0; }
};
struct ZeroController {
  CountOutput compute(const CountState&, int) { return {}; }
};
using CountStep = app::Step<CountState, int, CountOutput>;

}  // namespace

TEST_CASE("the loop reads the plant's truth once per step and once more for the last state", "[loop]") {
  constexpr long kSteps = 50;
  CountingPlant plant;
  ZeroController controller;
  const app::LoopResult r = app::simulate(plant, NoCommand{}, controller, kSteps, std::span<app::Observer<CountStep>* const>());
  CHECK(r.steps == kSteps);
  CHECK(plant.steps == kSteps);
  // Before issue 25 the divergence check read it a second time on every step (2 kSteps + 1).
  CHECK(plant.state_reads == kSteps + 1);
  CHECK(r.sim_time_s == Approx(kSteps * CountingPlant::kDt_s));
}

TEST_CASE("a divergence found before a step stops the loop without stepping", "[loop]") {
  constexpr long kDivergeAt = 7;
  CountingPlant plant;
  plant.diverge_at_step = kDivergeAt;
  ZeroController controller;
  const app::LoopResult r = app::simulate(plant, NoCommand{}, controller, 100, std::span<app::Observer<CountStep>* const>());
  REQUIRE(r.stop.has_value());
  CHECK(r.stop->kind == app::Stop::Kind::kDiverged);
  CHECK(r.stop->where == "at the chosen step");
  CHECK(plant.steps == kDivergeAt);
  CHECK(r.sim_time_s == Approx(kDivergeAt * CountingPlant::kDt_s));
}
