#include "controllers/leg/rigid_chain.h"

namespace quadsim {

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(),
       v.z(), 0.0, -v.x(),
       -v.y(), v.x(), 0.0;
  return S;
}

Mat3 axis_rotation(const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

ChainFrames chain_frames(const ChainGeometry& geometry, const Vec3& q) {
  ChainFrames f;
  Mat3 R_parent = Mat3::Identity();
  Vec3 o_parent = Vec3::Zero();
  for (std::size_t j = 0; j < kChainJoints; ++j) {
    f.o[j] = o_parent + R_parent * geometry.joint_origin[j];
    f.z[j] = R_parent * geometry.joint_axis[j];
    f.R[j] = R_parent * axis_rotation(geometry.joint_axis[j], q[j]);
    f.c[j] = f.o[j] + f.R[j] * geometry.links[j].com;
    R_parent = f.R[j];
    o_parent = f.o[j];
  }
  f.foot = f.o[2] + f.R[2] * geometry.foot;
  return f;
}

Mat3 chain_foot_jacobian(const ChainFrames& f) {
  Mat3 J;
  for (std::size_t j = 0; j < kChainJoints; ++j) J.col(j) = f.z[j].cross(f.foot - f.o[j]);
  return J;
}

Mat3 chain_foot_jacobian_dot(const ChainFrames& f, const Vec3& qd) {
  const Vec3 v_foot = chain_foot_jacobian(f) * qd;
  Mat3 Jd;
  Vec3 omega_parent = Vec3::Zero();  // angular velocity of link j-1
  for (std::size_t j = 0; j < kChainJoints; ++j) {
    // Velocity of joint j's origin, a point of link j-1.
    Vec3 v_joint = Vec3::Zero();
    for (std::size_t k = 0; k < j; ++k) v_joint += f.z[k].cross(f.o[j] - f.o[k]) * qd[k];
    const Vec3 z_dot = omega_parent.cross(f.z[j]);
    Jd.col(j) = z_dot.cross(f.foot - f.o[j]) + f.z[j].cross(v_foot - v_joint);
    omega_parent += f.z[j] * qd[j];
  }
  return Jd;
}

namespace {

// Linear and angular velocity Jacobians of link i's centre of mass.
struct LinkJacobians {
  Mat3 Jv = Mat3::Zero();
  Mat3 Jw = Mat3::Zero();
};

LinkJacobians link_jacobians(const ChainFrames& f, std::size_t i) {
  LinkJacobians out;
  for (std::size_t j = 0; j <= i; ++j) {
    out.Jv.col(j) = f.z[j].cross(f.c[i] - f.o[j]);
    out.Jw.col(j) = f.z[j];
  }
  return out;
}

Mat3 world_inertia(const ChainGeometry& geometry, const ChainFrames& f, std::size_t i) {
  return f.R[i] * geometry.links[i].inertia * f.R[i].transpose();
}

}  // namespace

Mat3 chain_mass_matrix(const ChainGeometry& geometry, const ChainFrames& f) {
  Mat3 M = Mat3::Zero();
  for (std::size_t i = 0; i < kChainJoints; ++i) {
    const LinkJacobians Ji = link_jacobians(f, i);
    M += geometry.links[i].mass * Ji.Jv.transpose() * Ji.Jv +
         Ji.Jw.transpose() * world_inertia(geometry, f, i) * Ji.Jw;
  }
  return M;
}

std::array<Mat3, kChainJoints> chain_mass_matrix_derivatives(const ChainGeometry& geometry,
                                                             const ChainFrames& f) {
  std::array<Mat3, kChainJoints> dM;
  // Each link's Jacobians and world inertia, once: every k below reads the same ones.
  std::array<LinkJacobians, kChainJoints> J;
  std::array<Mat3, kChainJoints> W;
  for (std::size_t i = 0; i < kChainJoints; ++i) {
    J[i] = link_jacobians(f, i);
    W[i] = world_inertia(geometry, f, i);
  }
  for (std::size_t k = 0; k < kChainJoints; ++k) {
    dM[k].setZero();
    // Derivatives of the frame quantities w.r.t. q_k: joint k turns everything downstream of it.
    const auto dz = [&](std::size_t j) -> Vec3 { return k < j ? Vec3(f.z[k].cross(f.z[j])) : Vec3::Zero(); };
    const auto d_origin = [&](std::size_t j) -> Vec3 {
      return k < j ? Vec3(f.z[k].cross(f.o[j] - f.o[k])) : Vec3::Zero();
    };
    for (std::size_t i = k; i < kChainJoints; ++i) {  // links upstream of joint k do not depend on q_k
      const LinkJacobians& Ji = J[i];
      const Vec3 dc = f.z[k].cross(f.c[i] - f.o[k]);
      Mat3 dJv = Mat3::Zero();
      Mat3 dJw = Mat3::Zero();
      for (std::size_t j = 0; j <= i; ++j) {
        dJv.col(j) = dz(j).cross(f.c[i] - f.o[j]) + f.z[j].cross(dc - d_origin(j));
        dJw.col(j) = dz(j);
      }
      const Mat3& Wi = W[i];
      const Mat3 dW = skew(f.z[k]) * Wi - Wi * skew(f.z[k]);  // d(R I R^T)/dq_k with dR/dq_k = [z_k]x R
      const double m = geometry.links[i].mass;
      const Mat3 dJvTJv = dJv.transpose() * Ji.Jv;
      const Mat3 dJwTWJw = dJw.transpose() * Wi * Ji.Jw;
      dM[k] += m * (dJvTJv + dJvTJv.transpose()) + dJwTWJw + dJwTWJw.transpose() +
               Ji.Jw.transpose() * dW * Ji.Jw;
    }
  }
  return dM;
}

Mat3 christoffel_coriolis(const std::array<Mat3, kChainJoints>& dM, const Vec3& qd) {
  Mat3 C = Mat3::Zero();
  for (std::size_t k = 0; k < kChainJoints; ++k)
    for (std::size_t j = 0; j < kChainJoints; ++j)
      for (std::size_t i = 0; i < kChainJoints; ++i)
        C(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * qd[i];
  return C;
}

Vec3 chain_coriolis_torque(const ChainGeometry& geometry, const ChainFrames& f, const Vec3& qd) {
  // Outward: each link's angular velocity and acceleration and its centre of mass's
  // acceleration, all in frame 0; joint 0's origin is fixed.
  std::array<Vec3, kChainJoints> w, a_c;
  std::array<Vec3, kChainJoints> alpha;
  Vec3 w_parent = Vec3::Zero(), alpha_parent = Vec3::Zero(), a_origin = Vec3::Zero();
  for (std::size_t i = 0; i < kChainJoints; ++i) {
    if (i > 0) {
      const Vec3 r = f.o[i] - f.o[i - 1];
      a_origin += alpha_parent.cross(r) + w_parent.cross(w_parent.cross(r));
    }
    const Vec3 w_joint = f.z[i] * qd[i];
    w[i] = w_parent + w_joint;
    alpha[i] = alpha_parent + w_parent.cross(w_joint);
    const Vec3 r_c = f.c[i] - f.o[i];
    a_c[i] = a_origin + alpha[i].cross(r_c) + w[i].cross(w[i].cross(r_c));
    w_parent = w[i];
    alpha_parent = alpha[i];
  }
  // Inward: the force and the moment about joint i's origin that link i's joint
  // carries, and their component on the joint's axis.
  Vec3 tau, f_child = Vec3::Zero(), n_child = Vec3::Zero();
  for (std::size_t k = kChainJoints; k-- > 0;) {
    const Mat3 W = world_inertia(geometry, f, k);
    const Vec3 F = geometry.links[k].mass * a_c[k];
    Vec3 n = W * alpha[k] + w[k].cross(W * w[k]) + (f.c[k] - f.o[k]).cross(F) + n_child;
    if (k + 1 < kChainJoints) n += (f.o[k + 1] - f.o[k]).cross(f_child);
    f_child += F;
    n_child = n;
    tau[static_cast<int>(k)] = f.z[k].dot(n);
  }
  return tau;
}

ChainCom chain_com(const ChainGeometry& geometry, const ChainFrames& f) {
  ChainCom out;
  for (std::size_t i = 0; i < kChainJoints; ++i) {
    const double m = geometry.links[i].mass;
    out.mass_kg += m;
    out.c += m * f.c[i];
    out.J += m * link_jacobians(f, i).Jv;
  }
  if (out.mass_kg > 0.0) {
    out.c /= out.mass_kg;
    out.J /= out.mass_kg;
  }
  return out;
}

Vec3 chain_gravity_torque(const ChainGeometry& geometry, const ChainFrames& f, const Vec3& g_0) {
  Vec3 G = Vec3::Zero();
  for (std::size_t i = 0; i < kChainJoints; ++i)
    G -= geometry.links[i].mass * link_jacobians(f, i).Jv.transpose() * g_0;
  return G;
}

double chain_potential_energy(const ChainGeometry& geometry, const ChainFrames& f, const Vec3& g_0) {
  double U = 0.0;
  for (std::size_t i = 0; i < kChainJoints; ++i) U -= geometry.links[i].mass * g_0.dot(f.c[i]);
  return U;
}

}  // namespace quadsim
