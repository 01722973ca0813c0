// The per-leg contact state machine of the locomotion controller: whether a
// leg is in stance, swinging, or searching for lost ground, advanced once per
// control step from the gait schedule and the foot's contact flag. Pure: no
// clock, no robot model, no footholds of its own (the caller passes the planned
// one in and re-plans it on the returned events).
//
//   stance    -> swing     on the schedule's stance -> swing edge (lift-off);
//   stance    -> searching after lost_contact_grace_s without contact, once the
//                          leg has touched the ground since the start;
//   swing     -> stance    on contact once early_contact_progress of the swing
//                          has passed: a nominal touch-down within
//                          touchdown_tolerance_s of the swing's scheduled end,
//                          an early one before that;
//   swing     -> searching without contact touchdown_tolerance_s after the
//                          scheduled end (a missed touch-down: the foot is late);
//   searching -> stance    on contact (after a missed touch-down: a late one);
//   searching             a search begun at a missed touch-down that finds no
//                          ground within lost_after_search_s has lost contact.
//
// Lost contact means the foot did not find the ground: in stance for the grace
// time, or below the planned foothold by as far as the search descends in
// lost_after_search_s. A foot that lands after the tolerance but before that is
// late, not lost, whatever the gait's timing: its lateness is its touch-down error.
//
// A leg that touched down early stays in stance until the next stance -> swing
// edge of the schedule. At most one event happens per step. Every touch-down
// that ends a scheduled swing (directly or through a search after a missed
// touch-down) records its timing error against the scheduled time.
#pragma once

#include <optional>

#include "controllers/locomotion/gait.h"
#include "core/types.h"

namespace quadsim {

struct ContactPhaseParams {
  double early_contact_progress = 0.5;  // contact after this swing fraction counts as touch-down
  double lost_contact_grace_s = 0.02;   // stance without contact this long -> lost contact, s
  // A touch-down this close to its scheduled time, either side, is nominal, s.
  // 0: any contact before the scheduled end is early, none at it is missed.
  double touchdown_tolerance_s = 0.0;
  // A search begun at a missed touch-down that finds no ground this long has lost it, s.
  double lost_after_search_s = 0.04;
};

// One leg's state. Positions are foot (toe sphere centre) points in the world frame, m.
struct ContactPhase {
  LegPhase phase = LegPhase::kStance;  // actual; a searching leg is in kSwing
  bool searching = false;              // late or lost, driven down until it touches
  bool ground_lost = false;            // this search has been counted as lost contact
  // The leg has had contact since the start: before it, a stance leg is landing
  // (a robot dropped from above), not losing the ground.
  bool landed = false;
  double swing_start_s = 0.0;          // lift-off time of the current swing
  double swing_duration_s = 0.0;       // the schedule's remaining swing time at lift-off
  Vec3 liftoff_W = Vec3::Zero();       // foot at lift-off
  Vec3 stance_foot_W = Vec3::Zero();   // foot at the last step in stance with contact
  std::optional<double> no_contact_since_s;  // first step of the current gap in stance
  double search_start_s = 0.0;
  Vec3 search_from_W = Vec3::Zero();   // where the search descends from
  // The scheduled touch-down of the swing in progress (or searched for after a
  // missed touch-down); unset in stance and in a search begun in stance.
  std::optional<double> scheduled_touchdown_s;
  // Contact time minus scheduled time of the last touch-down that had one, s
  // (negative: early). Set together with the touch-down event.
  double touchdown_error_s = 0.0;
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
  kEarlyTouchDown,   // contact in the late part of a swing, before the tolerance: stance at once
  kTouchDown,        // contact within the tolerance of the scheduled end: stance
  kLostContact,      // no contact in stance for the grace time: search from the foot
  kMissedTouchDown,  // no contact by the scheduled end plus the tolerance: late, search from the foothold
  kGroundNotFound,   // that search found no ground within lost_after_search_s: lost contact
  kSearchTouchDown,  // a searching foot found the ground
};

// Both ways a foot loses the ground (the controller's "lost contact" count).
inline bool is_lost_contact(ContactEvent e) {
  return e == ContactEvent::kLostContact || e == ContactEvent::kGroundNotFound;
}

// Advances `leg` by one control step and returns what happened in it.
ContactEvent advance(ContactPhase& leg, const ContactStepInput& in, const ContactPhaseParams& params);

}  // namespace quadsim
