// The simulated quadruped as the loop's plant (app/simulate.h): the Bullet
// world, the pushes of a scenario, and the sensor noise of what the
// controller sees.
#pragma once

#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "app/locomotion_config.h"
#include "app/run_config.h"
#include "sim/quadruped.h"

namespace quadsim::app {

class QuadrupedPlant {
 public:
  // The quadruped outlives the plant. Noise draws come from `seed` only.
  QuadrupedPlant(sim::Quadruped& quadruped, std::vector<PushConfig> pushes, const EstimationConfig& noise,
                 unsigned seed);

  RobotState state() const { return quadruped_.state(); }
  // Where the state is not finite or has exploded, naming the joint: a joint
  // angle or rate, or the base's speed or angular rate, beyond a physical bound,
  // or the base more than 1 m below the terrain under it. Distance travelled is
  // not divergence.
  std::optional<std::string> divergence(const RobotState& state) const;
  // The truth plus Gaussian noise (the estimation section); the simulator's state is untouched.
  RobotState sense(const RobotState& truth);
  // Applies the pushes active now, then steps the physics under the torques.
  void step(const RobotCommand& torques);

  // One more push, from push.t_s on.
  void add_push(const PushConfig& push) { pushes_.push_back(push); }
  // The force pushing the base at time t (world frame, N): the sum of the active pushes.
  Vec3 push_force_W(double time_s) const;
  // What the controller was given, for the summary.
  const char* state_source() const;

 private:
  sim::Quadruped& quadruped_;
  std::vector<PushConfig> pushes_;
  EstimationConfig noise_;
  std::mt19937_64 rng_;
};

sim::PhysicsOptions physics_options(const PhysicsConfig& physics);

// Loads the config's robot YAML and URDF (checking that base_link is the
// URDF's root) into a simulated quadruped on the given terrain (throws InputError).
std::unique_ptr<sim::Quadruped> load_quadruped(const RunConfig& config, const sim::Terrain& terrain);

// Puts the robot where a run starts: the base level, initial.base_height_m (or
// the robot's nominal.drop_height_m) above the terrain at the origin, the legs
// in the standing pose, at rest. Throws InputError, naming the key that set
// the height, when a foot would start inside the ground: scenarios call it
// when they are prepared, to check, and as each run starts.
void reset_to_start(sim::Quadruped& quadruped, const RunConfig& config, const std::string& config_file);

// Fell: the base below evaluation.min_base_height_m above the terrain under it, or tilted past max_tilt_rad.
bool fallen(const RobotState& state, const sim::PhysicsWorld& world, const EvaluationConfig& evaluation);

}  // namespace quadsim::app
