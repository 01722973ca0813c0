// Gait scheduling: Table 3.2 with the phase convention of ERRATA item 11.
#include <catch2/catch.hpp>

#include <cmath>

#include "controllers/locomotion/gait.h"

using namespace quadsim;

namespace {

constexpr LegPhase SW = LegPhase::kSwing;
constexpr LegPhase ST = LegPhase::kStance;
// Schedules are closed forms in double precision.
constexpr double kTimeTolerance_s = 1e-9;

Gait table_3_2(const std::string& name) {
  Gait g;
  g.name = name;
  if (name == "trot") {
    g.duty_factor = {0.6, 0.6, 0.6, 0.6};
    g.initial_phase = {0.9, 0.0, 0.0, 0.9};
    g.initial_state = {SW, ST, ST, SW};
  } else if (name == "pace") {
    g.duty_factor = {0.6, 0.6, 0.6, 0.6};
    g.initial_phase = {0.9, 0.0, 0.9, 0.0};
    g.initial_state = {SW, ST, SW, ST};
  } else if (name == "pronk") {
    g.duty_factor = {0.8, 0.8, 0.8, 0.8};
    g.initial_phase = {0.9, 0.9, 0.9, 0.9};
    g.initial_state = {SW, SW, SW, SW};
  } else {  // gallop
    g.duty_factor = {0.73, 0.73, 0.73, 0.73};
    g.initial_phase = {0.9, 0.9, 0.0, 0.0};
    g.initial_state = {SW, SW, ST, ST};
  }
  return g;
}

// Lift-off time of a leg in [0, T): where the schedule goes stance -> swing.
double lift_off(const Gait& g, Leg leg) {
  const double T = g.cycle_s(leg);
  for (int i = 0; i < 100000; ++i) {
    const double t = T * i / 100000.0;
    if (schedule(g, 0.0, leg, t).phase == ST && schedule(g, 0.0, leg, t + T / 100000.0).phase == SW) return t;
  }
  return NAN;
}

}  // namespace

TEST_CASE("gait: trot follows Table 3.2 with ERRATA 11's convention", "[gait]") {
  const Gait g = table_3_2("trot");
  // T = 0.3 / 0.6 = 0.5 s; swing = T - stance = 0.2 s (eq. 3.1).
  CHECK(g.cycle_s(Leg::FR) == Approx(0.5));
  CHECK(g.swing_duration_s(Leg::FR) == Approx(0.2));
  // FR starts "SW" at phase 0.9 >= 1 - duty = 0.4: it is in the other state, stance, for 0.05 s.
  // A reading that ignores the initial state (stance while phi < duty) would put FR in swing here.
  const LegSchedule fr0 = schedule(g, 0.0, Leg::FR, 0.0);
  CHECK(fr0.phase == ST);
  CHECK(fr0.remaining_s == Approx(0.05).margin(kTimeTolerance_s));
  // FR swings over [0.05, 0.25) s, FL over [0.3, 0.5) s: diagonal pairs alternate.
  CHECK(schedule(g, 0.0, Leg::FR, 0.1).phase == SW);
  CHECK(schedule(g, 0.0, Leg::RL, 0.1).phase == SW);
  CHECK(schedule(g, 0.0, Leg::FL, 0.1).phase == ST);
  CHECK(schedule(g, 0.0, Leg::RR, 0.1).phase == ST);
  CHECK(schedule(g, 0.0, Leg::FL, 0.4).phase == SW);
  CHECK(schedule(g, 0.0, Leg::FR, 0.4).phase == ST);
  const LegSchedule fr = schedule(g, 0.0, Leg::FR, 0.1);
  CHECK(fr.elapsed_s == Approx(0.05).margin(kTimeTolerance_s));
  CHECK(fr.remaining_s == Approx(0.15).margin(kTimeTolerance_s));
}

TEST_CASE("gait: phase offsets between legs for each gait of Table 3.2", "[gait]") {
  // Expected lift-off offsets (fraction of the cycle) of FL, RR, RL relative to FR.
  struct Expect {
    const char* gait;
    double fl, rr, rl;
  };
  for (const Expect& e : {Expect{"trot", 0.5, 0.5, 0.0}, Expect{"pace", 0.5, 0.0, 0.5},
                          Expect{"pronk", 0.0, 0.0, 0.0}, Expect{"gallop", 0.0, 0.63, 0.63}}) {
    INFO(e.gait);
    const Gait g = table_3_2(e.gait);
    const double T = g.cycle_s(Leg::FR);
    const double fr = lift_off(g, Leg::FR);
    auto offset = [&](Leg leg) { return std::fmod(lift_off(g, leg) - fr + 2 * T, T) / T; };
    constexpr double kScanTolerance = 1e-4;  // the lift-off scan's resolution, in cycles
    CHECK(offset(Leg::FL) == Approx(e.fl).margin(kScanTolerance));
    CHECK(offset(Leg::RR) == Approx(e.rr).margin(kScanTolerance));
    CHECK(offset(Leg::RL) == Approx(e.rl).margin(kScanTolerance));
  }
}

TEST_CASE("gait: contact plan over an MPC horizon predicts lift-off and touch-down", "[gait]") {
  const GaitScheduler s(table_3_2("trot"));
  const auto plan = s.contact_plan(0.0, 0.025, 10);
  REQUIRE(plan.size() == 10);
  // FR lifts off at 0.05 s: stance at steps 0-1, swing from step 2 (0.05 s) on.
  CHECK(plan[0][index(Leg::FR)]);
  CHECK(plan[1][index(Leg::FR)]);
  CHECK_FALSE(plan[2][index(Leg::FR)]);
  CHECK_FALSE(plan[9][index(Leg::FR)]);
  for (int k = 0; k < 10; ++k) CHECK(plan[k][index(Leg::FL)]);  // FL in stance until 0.3 s
}

TEST_CASE("gait: a change happens in phase, with no leg switching at the switch", "[gait]") {
  for (const char* next : {"pace", "pronk", "gallop"}) {
    INFO("trot -> " << next);
    GaitScheduler s(table_3_2("trot"));
    const Gait g = table_3_2(next);
    s.request(g, 0.1);  // requested while FR and RL swing
    REQUIRE(s.switch_time());
    const double ts = *s.switch_time();
    CHECK(ts >= 0.1);
    // At the switch every leg is in stance under both gaits (the window may open
    // right at ts, as the last foot of the old gait touches down).
    constexpr double kJustAfter_s = 1e-6;
    for (Leg leg : kAllLegs) {
      CHECK(schedule(table_3_2("trot"), 0.0, leg, ts + kJustAfter_s).phase == ST);  // old gait
      CHECK(s.at(leg, ts + kJustAfter_s).phase == ST);                             // new gait
    }
    CHECK(s.gait_at(ts + kJustAfter_s).name == next);
    CHECK(s.gait_at(ts - kJustAfter_s).name == "trot");
  }
}

TEST_CASE("gait: a gait with no all-stance instant cannot be switched to", "[gait]") {
  Gait walk_no_overlap;
  walk_no_overlap.name = "no-overlap";
  walk_no_overlap.duty_factor = {0.75, 0.75, 0.75, 0.75};
  walk_no_overlap.initial_phase = {0.0, 0.75, 0.5, 0.25};
  walk_no_overlap.initial_state = {ST, ST, ST, ST};
  CHECK_FALSE(next_all_stance(walk_no_overlap, 0.0, 0.0));
  GaitScheduler s(table_3_2("trot"));
  CHECK_THROWS_AS(s.request(walk_no_overlap, 0.0), std::invalid_argument);
}
