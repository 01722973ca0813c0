// Gait scheduling with the semantics of thesis Table 3.2, phase convention
// spelled out (ERRATA item 11):
//
//   cycle T_i = stance_duration / duty_i   (so swing = T_i - stance, eq. 3.1)
//   phi_i(t) = ((t - t0 + phase0_i T_i) mod T_i) / T_i
//   the leg keeps its initial state while phi_i < r_i, where r_i = duty_i for
//   an initial STANCE and r_i = 1 - duty_i for an initial SWING, and is in the
//   other state for phi_i >= r_i.
//
// t0 is the gait's clock origin; a gait change moves it so the switch happens
// in phase (see GaitScheduler::request).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/gait.h"
#include "core/types.h"

namespace quadsim {

// Throws std::invalid_argument naming the field and value when out of range.
void validate(const Gait& gait);

// Where a leg is in its schedule at a time.
struct LegSchedule {
  LegPhase phase = LegPhase::kStance;
  double elapsed_s = 0.0;    // time since this phase began
  double remaining_s = 0.0;  // time until it ends
  double duration_s() const { return elapsed_s + remaining_s; }
  double progress() const { return duration_s() > 0.0 ? elapsed_s / duration_s() : 1.0; }
};

// The state of one gait with its clock origin, as a pure function of time.
LegSchedule schedule(const Gait& gait, double t0_s, Leg leg, double t_s);

class GaitScheduler {
 public:
  explicit GaitScheduler(Gait gait, double t0_s = 0.0);

  // The schedule of a leg at time t (t may be in the future: the MPC's horizon).
  // A stance phase that runs across a gait switch reports its remaining time
  // under the gait active at t.
  LegSchedule at(Leg leg, double t_s) const;
  PerLeg<bool> stance_at(double t_s) const;
  // Scheduled stance at t0 + k dt for k = 0..steps-1, switches included.
  std::vector<PerLeg<bool>> contact_plan(double t0_s, double dt_s, int steps) const;

  // Asks for a change to `next` at or after t_s. The switch takes effect at
  // the first instant >= t_s when every leg is in stance under the current
  // gait; the new gait's clock is set so that all its legs are in stance then
  // too, at the start of its own all-stance window. No leg changes state at the
  // switch, so there is no stumble. Throws std::invalid_argument if either gait
  // has no instant with all four legs in stance.
  void request(const Gait& next, double t_s);

  const Gait& gait_at(double t_s) const;
  const Gait& current() const { return current_; }
  // Time of the pending switch, if any.
  std::optional<double> switch_time() const;

 private:
  struct Pending {
    Gait gait;
    double t0_s;
    double switch_s;
  };
  const Gait& active(double t_s, double* t0) const;

  Gait current_;
  double t0_s_;
  std::optional<Pending> pending_;
};

// First instant >= t_s at which every leg of the gait (clock t0) is in stance;
// nothing if the gait never has all four in stance.
std::optional<double> next_all_stance(const Gait& gait, double t0_s, double t_s);

}  // namespace quadsim
