// The kalman estimator (estimator.type: kalman; docs/design/estimation.md has the
// equations): an attitude filter on the IMU (gyro integration corrected by the
// accelerometer's gravity direction) and a linear Kalman filter in the style
// of Cheetah-Software's PositionVelocityEstimator and legged_control's
// LinearKalmanFilter, whose states are the base position and velocity and the
// four feet, driven by the IMU's acceleration and corrected by the legs'
// kinematics from the encoders. It reads sensor readings only, no truth
// beyond the start state, and nothing of Bullet.
#pragma once

#include <Eigen/Core>

#include "app/config/sensing_config.h"
#include "app/plant/sensors.h"
#include "controllers/leg/chain_leg.h"
#include "core/types.h"

namespace quadsim::app {

class KalmanEstimator {
 public:
  static constexpr int kStates = 6 + 3 * static_cast<int>(kNumLegs);  // p_W, v_W, then each foot's p_W
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;

  // legs: each leg's chain (sim::RobotModel::legs); foot_radius_m: the toe
  // sphere's, whose centre the foot states are.
  KalmanEstimator(const EstimatorConfig& config, const PerLeg<LegChainParams>& legs, double foot_radius_m, double dt_s);

  // Starts from a known state (the scenario's start: the base and feet where
  // the run puts them) on ground of height ground_z_W (the flat-ground measurement's).
  void reset(const RobotState& start, double ground_z_W);
  // One physics step's prediction from the IMU, then the legs' corrections.
  void update(const SensorReadings& r);

  // The base estimate: position, velocity, attitude and (from the gyro) angular rate.
  const BaseState& base() const { return base_; }
  // A leg's foot (toe centre) in the world from a base pose and its joint angles.
  Vec3 foot_W(Leg leg, const BaseState& base, const Vec3& q) const;
  const StateVector& x() const { return x_; }
  const StateMatrix& P() const { return P_; }
  const ChainLeg& leg(Leg l) const { return legs_[index(l)]; }

 private:
  // The velocity of a planted foot's toe centre as its sphere rolls without
  // slipping: the calf's angular velocity (world) crossed with the radius, up.
  Vec3 rolling_velocity_W(Leg leg, const Vec3& q, const Vec3& qd, const Vec3& omega_W) const;
  void predict_attitude(const ImuReading& imu);
  void predict(const SensorReadings& r);
  void correct(const SensorReadings& r);

  EstimatorConfig config_;
  PerLeg<ChainLeg> legs_;
  double foot_radius_m_;
  double dt_s_;
  double ground_z_W_ = 0.0;
  Quat R_WB_ = Quat::Identity();
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Identity();
  BaseState base_;
};

}  // namespace quadsim::app
