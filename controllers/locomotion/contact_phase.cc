#include "controllers/locomotion/contact_phase.h"

namespace quadsim {
namespace {

// A time this close to a swing's scheduled end (or the end of its tolerance) counts as reached, s.
constexpr double kTimeEpsilon_s = 1e-9;

void touch_down(ContactPhase& leg, double t_s) {
  leg.phase = LegPhase::kStance;
  leg.landed = true;
  leg.searching = false;
  leg.ground_lost = false;
  leg.no_contact_since_s.reset();
  if (leg.scheduled_touchdown_s) leg.touchdown_error_s = t_s - *leg.scheduled_touchdown_s;
  leg.scheduled_touchdown_s.reset();
}

void start_search(ContactPhase& leg, double t_s, const Vec3& from_W) {
  leg.phase = LegPhase::kSwing;
  leg.searching = true;
  leg.ground_lost = false;
  leg.search_start_s = t_s;
  leg.search_from_W = from_W;
}

ContactEvent advance_stance(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params) {
  if (in.lift_off_due) {
    leg.phase = LegPhase::kSwing;
    leg.searching = false;
    leg.swing_start_s = in.t_s;
    leg.swing_duration_s = in.schedule.remaining_s;
    leg.scheduled_touchdown_s = in.t_s + in.schedule.remaining_s;
    leg.liftoff_W = in.p_foot_W;
    return ContactEvent::kLiftOff;
  }
  if (in.contact) {
    leg.landed = true;
    leg.no_contact_since_s.reset();
    return ContactEvent::kNone;
  }
  if (!leg.landed) return ContactEvent::kNone;  // still landing from the start's drop
  if (!leg.no_contact_since_s) leg.no_contact_since_s = in.t_s;
  if (in.t_s - *leg.no_contact_since_s < params.lost_contact_grace_s) return ContactEvent::kNone;
  start_search(leg, in.t_s, in.p_foot_W);
  leg.ground_lost = true;
  leg.scheduled_touchdown_s.reset();  // nothing scheduled to meet
  return ContactEvent::kLostContact;
}

ContactEvent advance_swing(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params) {
  const double progress = (in.t_s - leg.swing_start_s) / leg.swing_duration_s;
  const double late_s = in.t_s - (leg.swing_start_s + leg.swing_duration_s);  // > 0: past the scheduled end
  const double tolerance_s = params.touchdown_tolerance_s;
  if (in.contact && progress >= params.early_contact_progress) {
    touch_down(leg, in.t_s);
    return late_s < -tolerance_s - kTimeEpsilon_s ? ContactEvent::kEarlyTouchDown : ContactEvent::kTouchDown;
  }
  if (late_s < tolerance_s - kTimeEpsilon_s) return ContactEvent::kNone;
  start_search(leg, in.t_s, in.p_foothold_W);
  return ContactEvent::kMissedTouchDown;
}

}  // namespace

ContactEvent advance(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params) {
  ContactEvent event = ContactEvent::kNone;
  if (leg.phase == LegPhase::kStance) {
    event = advance_stance(leg, in, params);
  } else if (leg.searching) {
    if (in.contact) {
      touch_down(leg, in.t_s);
      event = ContactEvent::kSearchTouchDown;
    } else if (!leg.ground_lost && in.t_s - leg.search_start_s >= params.lost_after_search_s - kTimeEpsilon_s) {
      leg.ground_lost = true;
      event = ContactEvent::kGroundNotFound;
    }
  } else {
    event = advance_swing(leg, in, params);
  }
  // The ground the leg stands on, kept current while it carries the robot.
  if (leg.phase == LegPhase::kStance && in.contact) leg.stance_foot_W = in.p_foot_W;
  return event;
}

}  // namespace quadsim
