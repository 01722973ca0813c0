#include "app/plant/state_estimator.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadsim::app {
namespace {

constexpr int kP = 0;  // state offsets: position, velocity, feet
constexpr int kV = 3;
constexpr int foot_offset(Leg leg) { return 6 + 3 * static_cast<int>(index(leg)); }
// The start is known to the simulator's rounding; a tiny variance keeps P positive definite.
constexpr double kInitialVariance = 1e-8;
// At most three rows per foot: its position relative to the base, the base
// velocity it implies in stance, and its height on flat ground.
constexpr int kMaxRows = 7 * static_cast<int>(kNumLegs);

// The rotation by the vector phi (its axis, its norm the angle).
Quat exp_map(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Quat(Eigen::AngleAxisd(angle, phi / angle));
}

}  // namespace

Vec3 KalmanEstimator::rolling_velocity_W(Leg leg, const Vec3& q, const Vec3& qd, const Vec3& omega_W) const {
  // The calf's angular velocity: the base's, the abduction's about +-x, and the
  // hip pitch's and knee's about the y axis the abduction has turned.
  const LegChainParams& p = legs_[index(leg)].params();
  const double abduction_rad = p.abduction_axis_sign * q.x();
  const Vec3 y_B = Eigen::AngleAxisd(abduction_rad, Vec3::UnitX()) * Vec3::UnitY();
  const Vec3 omega_calf_B = p.abduction_axis_sign * qd.x() * Vec3::UnitX() +
                            (p.hip_pitch_axis_sign * qd.y() + p.knee_axis_sign * qd.z()) * y_B;
  const Vec3 omega_calf_W = omega_W + R_WB_ * omega_calf_B;
  // The toe sphere rolls on the ground: its lowest point is at rest, its centre moves.
  return omega_calf_W.cross(Vec3(0.0, 0.0, foot_radius_m_));
}

KalmanEstimator::KalmanEstimator(const EstimatorConfig& config, const PerLeg<LegChainParams>& legs, double foot_radius_m,
                                 double dt_s)
    : config_(config),
      legs_{ChainLeg(legs[0], "FR leg"), ChainLeg(legs[1], "FL leg"), ChainLeg(legs[2], "RR leg"), ChainLeg(legs[3], "RL leg")},
      foot_radius_m_(foot_radius_m),
      dt_s_(dt_s) {}

void KalmanEstimator::reset(const RobotState& start, double ground_z_W) {
  ground_z_W_ = ground_z_W;
  R_WB_ = start.base.R_WB.normalized();
  x_.setZero();
  x_.segment<3>(kP) = start.base.p_W;
  x_.segment<3>(kV) = start.base.v_W;
  for (Leg leg : kAllLegs) x_.segment<3>(foot_offset(leg)) = start.legs[index(leg)].p_foot_W;
  P_ = kInitialVariance * StateMatrix::Identity();
  base_ = start.base;
}

Vec3 KalmanEstimator::foot_W(Leg leg, const BaseState& base, const Vec3& q) const {
  const ChainLeg& model = legs_[index(leg)];
  return base.p_W + base.R_WB * (model.params().p_BH + model.foot_position(q));
}

void KalmanEstimator::predict_attitude(const ImuReading& imu) {
  // Mahony's complementary filter with a proportional term only: the
  // accelerometer's direction is "up" while the base does not accelerate much.
  Vec3 omega_B = imu.gyro_B;
  const double f = imu.accel_B.norm();
  if (config_.attitude_gain_per_s > 0.0 && std::abs(f - kGravity) < config_.attitude_accel_gate * kGravity && f > 0.0) {
    const Vec3 up_B_estimated = R_WB_.conjugate() * Vec3::UnitZ();
    omega_B += config_.attitude_gain_per_s * (imu.accel_B / f).cross(up_B_estimated);
  }
  R_WB_ = (R_WB_ * exp_map(omega_B * dt_s_)).normalized();
}

void KalmanEstimator::predict(const SensorReadings& r) {
  predict_attitude(r.imu);
  const double dt = dt_s_;
  // The world acceleration from the specific force, on the simulator's
  // semi-implicit Euler step: v' = v + a dt, p' = p + v' dt.
  const Vec3 a_W = R_WB_ * r.imu.accel_B - Vec3(0.0, 0.0, kGravity);
  x_.segment<3>(kV) += a_W * dt;
  x_.segment<3>(kP) += x_.segment<3>(kV) * dt;
  // A planted foot's state (its toe sphere's centre) moves as the sphere rolls.
  const Vec3 omega_W = R_WB_ * r.imu.gyro_B;
  for (Leg leg : kAllLegs) {
    const LegReading& l = r.legs[index(leg)];
    if (l.contact && l.all_valid()) x_.segment<3>(foot_offset(leg)) += rolling_velocity_W(leg, l.q, l.qd, omega_W) * dt;
  }
  StateMatrix F = StateMatrix::Identity();
  F.block<3, 3>(kP, kV) = dt * Mat3::Identity();
  P_ = F * P_ * F.transpose();
  const auto add = [&](int at, double density) { P_.block<3, 3>(at, at) += density * density * dt * Mat3::Identity(); };
  add(kP, config_.process_noise_position_m_per_sqrt_s);
  add(kV, config_.process_noise_velocity_mps_per_sqrt_s);
  for (Leg leg : kAllLegs) {
    const LegReading& l = r.legs[index(leg)];
    const bool planted = l.contact && l.all_valid();
    add(foot_offset(leg), planted ? config_.process_noise_foot_m_per_sqrt_s : config_.process_noise_swing_foot_m_per_sqrt_s);
  }
}

void KalmanEstimator::correct(const SensorReadings& r) {
  Eigen::Matrix<double, kMaxRows, kStates> H = Eigen::Matrix<double, kMaxRows, kStates>::Zero();
  Eigen::Matrix<double, kMaxRows, 1> y = Eigen::Matrix<double, kMaxRows, 1>::Zero();
  Eigen::Matrix<double, kMaxRows, 1> variance = Eigen::Matrix<double, kMaxRows, 1>::Zero();
  int rows = 0;
  const Mat3 R = R_WB_.toRotationMatrix();
  const Vec3 omega_W = R * r.imu.gyro_B;
  for (Leg leg : kAllLegs) {
    const LegReading& l = r.legs[index(leg)];
    if (!l.all_valid()) continue;  // an encoder out: this leg says nothing
    const ChainLeg& model = legs_[index(leg)];
    const Vec3 r_W = R * (model.params().p_BH + model.foot_position(l.q));
    const int f = foot_offset(leg);
    // The foot relative to the base, from the encoders: p_foot - p = R (p_BH + fk(q)).
    H.block<3, 3>(rows, kP) = -Mat3::Identity();
    H.block<3, 3>(rows, f) = Mat3::Identity();
    y.segment<3>(rows) = r_W;
    variance.segment<3>(rows).setConstant(config_.kinematics_position_noise_m * config_.kinematics_position_noise_m);
    rows += 3;
    if (!l.contact) continue;
    // A planted foot's toe centre moves only as its sphere rolls: v = v_roll - (omega x r + R J(q) q').
    H.block<3, 3>(rows, kV) = Mat3::Identity();
    y.segment<3>(rows) = rolling_velocity_W(leg, l.q, l.qd, omega_W) - (omega_W.cross(r_W) + R * model.jacobian(l.q) * l.qd);
    variance.segment<3>(rows).setConstant(config_.kinematics_velocity_noise_mps * config_.kinematics_velocity_noise_mps);
    rows += 3;
    if (config_.flat_ground) {
      H(rows, f + 2) = 1.0;
      y(rows) = ground_z_W_ + foot_radius_m_;
      variance(rows) = config_.foot_height_noise_m * config_.foot_height_noise_m;
      rows += 1;
    }
  }
  if (rows == 0) return;
  const Eigen::MatrixXd Hr = H.topRows(rows);
  const Eigen::MatrixXd PHt = P_ * Hr.transpose();
  Eigen::MatrixXd S = Hr * PHt;
  S.diagonal() += variance.head(rows);
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  const Eigen::VectorXd innovation = y.head(rows) - Hr * x_;
  x_ += PHt * ldlt.solve(innovation);
  // Joseph's form would cost a second product; the symmetric part keeps P a covariance.
  P_ -= PHt * ldlt.solve(PHt.transpose());
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

void KalmanEstimator::update(const SensorReadings& r) {
  predict(r);
  correct(r);
  base_.p_W = x_.segment<3>(kP);
  base_.v_W = x_.segment<3>(kV);
  base_.R_WB = R_WB_;
  base_.omega_W = R_WB_ * r.imu.gyro_B;
}

}  // namespace quadsim::app
