#include "controllers/locomotion/contact_phase.h"

namespace quadsim {
namespace {

// A swing this close (as a fraction) to its scheduled end counts as ended.
constexpr double kSwingEndTolerance = 1e-9;

void touch_down(ContactPhase& leg) {
  leg.phase = LegPhase::kStance;
  leg.searching = false;
  leg.no_contact_since_s.reset();
}

void start_search(ContactPhase& leg, double t_s, const Vec3& from_W) {
  leg.phase = LegPhase::kSwing;
  leg.searching = true;
  leg.search_start_s = t_s;
  leg.search_from_W = from_W;
}

ContactEvent advance_stance(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params) {
  if (in.lift_off_due) {
    leg.phase = LegPhase::kSwing;
    leg.searching = false;
    leg.swing_start_s = in.t_s;
    leg.swing_duration_s = in.schedule.remaining_s;
    leg.liftoff_W = in.p_foot_W;
    return ContactEvent::kLiftOff;
  }
  if (in.contact) {
    leg.no_contact_since_s.reset();
    return ContactEvent::kNone;
  }
  if (!leg.no_contact_since_s) leg.no_contact_since_s = in.t_s;
  if (in.t_s - *leg.no_contact_since_s < params.lost_contact_grace_s) return ContactEvent::kNone;
  start_search(leg, in.t_s, in.p_foot_W);
  return ContactEvent::kLostContact;
}

ContactEvent advance_swing(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params) {
  const double progress = (in.t_s - leg.swing_start_s) / leg.swing_duration_s;
  if (in.contact && progress >= params.early_contact_progress && progress < 1.0) {
    touch_down(leg);
    return ContactEvent::kEarlyTouchDown;
  }
  if (progress < 1.0 - kSwingEndTolerance) return ContactEvent::kNone;
  if (in.contact) {
    touch_down(leg);
    return ContactEvent::kTouchDown;
  }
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
      touch_down(leg);
      event = ContactEvent::kSearchTouchDown;
    }
  } else {
    event = advance_swing(leg, in, params);
  }
  // The ground the leg stands on, kept current while it carries the robot.
  if (leg.phase == LegPhase::kStance && in.contact) leg.stance_foot_W = in.p_foot_W;
  return event;
}

}  // namespace quadsim
