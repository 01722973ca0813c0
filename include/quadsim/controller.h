// Your own controller in the loop.
//
// A Controller replaces the built-in one for all four legs: every physics
// step (1 kHz) it is given the state its controller may know and the command
// in force, and returns the 12 joint torques. A SwingController replaces only
// the swing law of the built-in locomotion controller: the gait scheduler, the
// stance MPC and the contact logic stay, and for each leg in swing it is given
// the reference the built-in swing law would track. Both must be functions of
// what they are given and of their own state only (no clock, no globals), so
// that a run stays deterministic. quadsim clamps the torques to the robot's
// limits, as it does the built-in controllers'.
#pragma once

#include "quadsim/state.h"

namespace quadsim {

class Controller {
 public:
  virtual ~Controller() = default;
  // Joint torques, N m, FR FL RR RL x abduction hip knee.
  virtual Vector12 compute(const State& state, const MotionCommand& command) = 0;
};

// Where a swing foot should be now, from the built-in swing trajectory.
struct SwingReference {
  // The foot relative to the moving hip, hip-frame axes: m, m/s, m/s^2.
  Vector3 position = Vector3::Zero();
  Vector3 velocity = Vector3::Zero();
  Vector3 acceleration = Vector3::Zero();
  // The same motion in joint space (the leg's inverse kinematics): rad, rad/s, rad/s^2.
  Vector3 q = Vector3::Zero();
  Vector3 qd = Vector3::Zero();
  Vector3 qdd = Vector3::Zero();
  Vector3 foot_position_world = Vector3::Zero();  // the reference in world, m
  Vector3 foothold_world = Vector3::Zero();       // where the swing ends, m
  Vector3 gravity_hip = Vector3::Zero();          // gravity in hip-frame axes, m/s^2
};

class SwingController {
 public:
  virtual ~SwingController() = default;
  // The torques of one leg (0..3: FR, FL, RR, RL) in swing, N m; phase runs
  // from 0 at lift-off to 1 at the scheduled touch-down.
  virtual Vector3 compute(int leg, double phase, const SwingReference& reference, const State& state) = 0;
};

}  // namespace quadsim
