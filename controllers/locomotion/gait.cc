#include "controllers/locomotion/gait.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace quadsim {
namespace {

// Stance is checked this long after a candidate instant, past any boundary rounding.
constexpr double kBoundaryProbe_s = 1e-9;

double state_boundary(const Gait& g, Leg leg) {
  const double duty = g.duty_factor[index(leg)];
  return g.initial_state[index(leg)] == LegPhase::kStance ? duty : 1.0 - duty;
}

bool all_stance(const Gait& g, double t0, double t) {
  for (Leg leg : kAllLegs)
    if (schedule(g, t0, leg, t).phase != LegPhase::kStance) return false;
  return true;
}

}  // namespace

void validate(const Gait& g) {
  auto fail = [&](const std::string& field, double value, const std::string& expected) {
    std::ostringstream s;
    s << "gait '" << g.name << "': " << field << " = " << value << ", expected " << expected;
    throw std::invalid_argument(s.str());
  };
  if (!(g.stance_duration_s > 0.0) || !std::isfinite(g.stance_duration_s))
    fail("stance_duration_s", g.stance_duration_s, "> 0");
  for (Leg leg : kAllLegs) {
    const std::string l(name(leg));
    const double duty = g.duty_factor[index(leg)];
    const double phase = g.initial_phase[index(leg)];
    if (!(duty > 0.0 && duty <= 1.0)) fail("duty_factor[" + l + "]", duty, "a value in (0, 1]");
    if (!(phase >= 0.0 && phase < 1.0)) fail("initial_phase[" + l + "]", phase, "a value in [0, 1)");
  }
}

LegSchedule schedule(const Gait& g, double t0, Leg leg, double t) {
  const double T = g.cycle_s(leg);
  double phi = std::fmod(t - t0 + g.initial_phase[index(leg)] * T, T) / T;
  if (phi < 0.0) phi += 1.0;
  const double r = state_boundary(g, leg);
  const LegPhase initial = g.initial_state[index(leg)];
  const LegPhase other = initial == LegPhase::kStance ? LegPhase::kSwing : LegPhase::kStance;
  LegSchedule s;
  if (phi < r) {
    s.phase = initial;
    s.elapsed_s = phi * T;
    s.remaining_s = (r - phi) * T;
  } else {
    s.phase = other;
    s.elapsed_s = (phi - r) * T;
    s.remaining_s = (1.0 - phi) * T;
  }
  // A duty factor of 1 means permanent stance.
  if (initial == LegPhase::kStance && r >= 1.0) s.remaining_s = std::numeric_limits<double>::infinity();
  return s;
}

std::optional<double> next_all_stance(const Gait& g, double t0, double t) {
  if (all_stance(g, t0, t + kBoundaryProbe_s)) return t;
  // Otherwise the window opens when some leg enters stance: try those instants in order.
  std::vector<double> candidates;
  double longest = 0.0;
  for (Leg leg : kAllLegs) longest = std::max(longest, g.cycle_s(leg));
  for (Leg leg : kAllLegs) {
    const double T = g.cycle_s(leg);
    const double entry_phase = g.initial_state[index(leg)] == LegPhase::kStance ? 0.0 : state_boundary(g, leg);
    const double first = t0 - g.initial_phase[index(leg)] * T + entry_phase * T;
    double k = std::ceil((t - first) / T);
    for (double tk = first + k * T; tk <= t + 4.0 * longest; tk += T)
      if (tk >= t) candidates.push_back(tk);
  }
  std::sort(candidates.begin(), candidates.end());
  for (double c : candidates)
    if (all_stance(g, t0, c + kBoundaryProbe_s)) return c;
  return std::nullopt;
}

GaitScheduler::GaitScheduler(Gait gait, double t0_s) : current_(std::move(gait)), t0_s_(t0_s) { validate(current_); }

const Gait& GaitScheduler::active(double t, double* t0) const {
  if (pending_ && t >= pending_->switch_s) {
    *t0 = pending_->t0_s;
    return pending_->gait;
  }
  *t0 = t0_s_;
  return current_;
}

LegSchedule GaitScheduler::at(Leg leg, double t) const {
  double t0 = 0.0;
  const Gait& g = active(t, &t0);
  return schedule(g, t0, leg, t);
}

PerLeg<bool> GaitScheduler::stance_at(double t) const {
  PerLeg<bool> out{};
  for (Leg leg : kAllLegs) out[index(leg)] = at(leg, t).phase == LegPhase::kStance;
  return out;
}

std::vector<PerLeg<bool>> GaitScheduler::contact_plan(double t0, double dt, int steps) const {
  std::vector<PerLeg<bool>> plan;
  plan.reserve(steps);
  for (int k = 0; k < steps; ++k) plan.push_back(stance_at(t0 + k * dt));
  return plan;
}

void GaitScheduler::request(const Gait& next, double t) {
  validate(next);
  // A switch already in effect becomes the current gait.
  if (pending_ && t >= pending_->switch_s) {
    current_ = pending_->gait;
    t0_s_ = pending_->t0_s;
  }
  pending_.reset();
  const std::optional<double> switch_s = next_all_stance(current_, t0_s_, t);
  if (!switch_s) throw std::invalid_argument("gait '" + current_.name + "' never has all four legs in stance");
  const std::optional<double> window = next_all_stance(next, 0.0, 0.0);
  if (!window) throw std::invalid_argument("gait '" + next.name + "' never has all four legs in stance");
  pending_ = Pending{next, *switch_s - *window, *switch_s};
}

const Gait& GaitScheduler::gait_at(double t) const {
  double t0 = 0.0;
  return active(t, &t0);
}

std::optional<double> GaitScheduler::switch_time() const {
  if (!pending_) return std::nullopt;
  return pending_->switch_s;
}

}  // namespace quadsim
