// The per-leg contact state machine of the locomotion controller: whether a
// leg is in stance, swinging, or searching for lost ground, advanced once per
// control step from the gait schedule and the foot's contact flag. Pure: no
// clock, no robot model, no footholds of its own (the caller passes the planned
// one in and re-plans it on the returned events).
//
//   stance    -> swing     on the schedule's stance -> swing edge (lift-off);
//   stance    -> searching after lost_contact_grace_s without contact;
//   swing     -> stance    on contact once early_contact_progress of the swing
//                          has passed (early), or at the swing's end with contact;
//   swing     -> searching at the swing's end without contact;
//   searching -> stance    on contact.
//
// A leg that touched down early stays in stance until the next stance -> swing
// edge of the schedule. At most one event happens per step.
#pragma once

#include <optional>

#include "controllers/locomotion/gait.h"
#include "core/types.h"

namespace quadsim {

struct ContactPhaseParams {
  double early_contact_progress = 0.5;  // contact after this swing fraction counts as touch-down
  double lost_contact_grace_s = 0.02;   // stance without contact this long -> lost contact, s
};

// One leg's state. Positions are foot (toe sphere centre) points in the world frame, m.
struct ContactPhase {
  LegPhase phase = LegPhase::kStance;  // actual; a searching leg is in kSwing
  bool searching = false;              // lost contact, driven down until it touches
  double swing_start_s = 0.0;          // lift-off time of the current swing
  double swing_duration_s = 0.0;       // the schedule's remaining swing time at lift-off
  Vec3 liftoff_W = Vec3::Zero();       // foot at lift-off
  Vec3 stance_foot_W = Vec3::Zero();   // foot at the last step in stance with contact
  std::optional<double> no_contact_since_s;  // first step of the current gap in stance
  double search_start_s = 0.0;
  Vec3 search_from_W = Vec3::Zero();   // where the search descends from
};

// What one control step sees of the schedule and the foot.
struct ContactStepInput {
  double t_s = 0.0;
  LegSchedule schedule;                // at t_s; remaining_s sets the length of a swing begun now
  bool lift_off_due = false;           // the schedule went stance -> swing since the last step
  bool contact = false;
  Vec3 p_foot_W = Vec3::Zero();
  Vec3 p_foothold_W = Vec3::Zero();    // planned touch-down point: a missed touch-down searches below it
};

enum class ContactEvent {
  kNone,
  kLiftOff,          // swing begins at the schedule's edge
  kEarlyTouchDown,   // contact in the late part of a swing: stance at once
  kTouchDown,        // the swing reached its scheduled end with contact
  kLostContact,      // no contact in stance for the grace time: search from the foot
  kMissedTouchDown,  // the swing ended without contact: search from the foothold
  kSearchTouchDown,  // a searching foot found the ground
};

// Both ways a leg starts searching (the controller's "lost contact" count).
inline bool starts_search(ContactEvent e) {
  return e == ContactEvent::kLostContact || e == ContactEvent::kMissedTouchDown;
}

// Advances `leg` by one control step and returns what happened in it.
ContactEvent advance(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params);

}  // namespace quadsim
