#include "sim/physics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "core/input_error.h"

namespace quadsim::sim {
namespace {

// Collision groups: the ground collides with the robot; the robot's links do not
// collide with each other (no self collision).
constexpr int kGroundGroup = 1;
constexpr int kRobotGroup = 2;
// Convex margins: Bullet's 4 cm default would inflate every hull and cylinder.
constexpr double kConvexMargin = 0.001;
// Terrain slabs reach this far (m) each way from the origin (physics.h).
constexpr double kFarHalfExtent_m = kGroundReach_m;
// Depth of the flat slabs around a height field, below the field's lowest point (m).
constexpr double kSurroundDepth_m = 1.0;
// The incline's box below its top face (m): deep enough that its ends stay inside the ground.
constexpr double kInclineThickness_m = 0.5;
// Floors for bodies that need inertia but have none (see principal_frame).
constexpr double kMinPrincipalInertia = 1e-9;
constexpr double kMinLinkMass = 1e-6;
constexpr double kMaxCoordinateVelocity = 1e6;

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btQuaternion bt(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Quat eig(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }
btTransform bt(const Eigen::Isometry3d& T) { return btTransform(bt(Quat(T.linear())), bt(Vec3(T.translation()))); }
Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = eig(T.getRotation()).normalized().toRotationMatrix();
  out.translation() = eig(T.getOrigin());
  return out;
}

// The frame Bullet simulates a link in: its COM with principal axes.
struct PrincipalFrame {
  Eigen::Isometry3d T_LB = Eigen::Isometry3d::Identity();  // URDF link frame to Bullet link frame
  Vec3 inertia_diag = Vec3::Zero();
  double mass = 0.0;
};

// Exact mass and inertia, except where Bullet's articulated-body algorithm would
// divide by zero: a floating root, or a massless link on a movable joint.
PrincipalFrame principal_frame(const LinkDescription& link, bool needs_inertia) {
  Eigen::SelfAdjointEigenSolver<Mat3> solver(link.inertia_I);
  Mat3 axes = solver.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  PrincipalFrame pf;
  pf.T_LB = link.T_LI;
  pf.T_LB.linear() = link.T_LI.linear() * axes;
  pf.inertia_diag = solver.eigenvalues().cwiseMax(0.0);
  pf.mass = link.mass_kg;
  if (needs_inertia && (pf.mass < kMinLinkMass || pf.inertia_diag.minCoeff() < kMinPrincipalInertia)) {
    pf.mass = std::max(pf.mass, kMinLinkMass);
    pf.inertia_diag = pf.inertia_diag.cwiseMax(kMinPrincipalInertia);
  }
  return pf;
}

}  // namespace

struct PhysicsWorld::Impl {
  RobotDescription description;
  PhysicsOptions options;
  double time_s = 0.0;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // index = description link
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> ground_objects;
  std::vector<double> height_data;  // owned for btHeightfieldTerrainShape
  std::map<int, std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;  // by joint

  std::vector<PrincipalFrame> frames;  // by description link
  std::vector<int> movable;            // movable joint -> description joint
  Eigen::VectorXd tau;
  Eigen::VectorXd last_tau;

  // Description link i > 0 is Bullet link i - 1 (parents first); the root is the base.
  static int bullet_link(int link) { return link - 1; }
  int joint_link(int joint) const { return bullet_link(description.joints[movable[joint]].child_link); }

  btCollisionShape* own(std::unique_ptr<btCollisionShape> s) {
    shapes.push_back(std::move(s));
    return shapes.back().get();
  }

  // One convex hull per mesh in the file, so a convex decomposition (V-HACD) stays one.
  btCollisionShape* make_mesh_hulls(const Shape& shape) {
    const aiScene* scene = aiImportFile(shape.mesh.c_str(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
    if (!scene || scene->mNumMeshes == 0)
      throw input_error(description.source.string(), "mesh '" + shape.mesh.string() + "'",
                        std::string("assimp cannot read it: ") + aiGetErrorString());
    auto compound = std::make_unique<btCompoundShape>();
    btTransform identity;
    identity.setIdentity();
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
      const aiMesh* mesh = scene->mMeshes[m];
      auto hull = std::make_unique<btConvexHullShape>();
      for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
        const aiVector3D& p = mesh->mVertices[v];
        hull->addPoint(btVector3(p.x * shape.mesh_scale.x(), p.y * shape.mesh_scale.y(), p.z * shape.mesh_scale.z()),
                       false);
      }
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      hull->setMargin(kConvexMargin);
      compound->addChildShape(identity, own(std::move(hull)));
    }
    aiReleaseImport(scene);
    return own(std::move(compound));
  }

  btCollisionShape* make_shape(const Shape& shape) {
    switch (shape.type) {
      case Shape::Type::kBox: return own(std::make_unique<btBoxShape>(bt(Vec3(shape.box_size / 2.0))));
      case Shape::Type::kCylinder: {
        auto s = std::make_unique<btCylinderShapeZ>(btVector3(shape.radius, shape.radius, shape.length / 2.0));
        s->setMargin(kConvexMargin);
        return own(std::move(s));
      }
      case Shape::Type::kSphere: return own(std::make_unique<btSphereShape>(shape.radius));
      case Shape::Type::kMesh: return make_mesh_hulls(shape);
    }
    return nullptr;
  }

  void build_ground() {
    if (!options.ground) return;
    auto add = [&](btCollisionShape* shape, const btTransform& pose) {
      auto object = std::make_unique<btCollisionObject>();
      object->setCollisionShape(shape);
      object->setWorldTransform(pose);
      object->setFriction(options.terrain.friction);
      world->addCollisionObject(object.get(), kGroundGroup, kRobotGroup);
      ground_objects.push_back(std::move(object));
    };
    btTransform identity;
    identity.setIdentity();
    auto add_plane = [&](double z_m) { add(own(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), z_m)), identity); };
    // A level stretch of ground: x in [x_lo_m, x_hi_m], every y, from z_lo_m up to its top z_hi_m.
    auto add_slab = [&](double x_lo_m, double x_hi_m, double z_lo_m, double z_hi_m) {
      btTransform pose = identity;
      pose.setOrigin(btVector3((x_lo_m + x_hi_m) / 2.0, 0.0, (z_lo_m + z_hi_m) / 2.0));
      add(own(std::make_unique<btBoxShape>(btVector3((x_hi_m - x_lo_m) / 2.0, kFarHalfExtent_m, (z_hi_m - z_lo_m) / 2.0))), pose);
    };
    const Terrain& t = options.terrain;
    switch (t.type) {
      case Terrain::Type::kFlat: add_plane(0.0); break;
      case Terrain::Type::kStep:
        // The lower level is the plane; the upper one a slab down to it, on its side of the edge.
        if (t.step_height_m >= 0.0) {
          add_plane(0.0);
          add_slab(t.step_x_m, t.step_x_m + 2.0 * kFarHalfExtent_m, 0.0, t.step_height_m);
        } else {
          add_plane(t.step_height_m);
          add_slab(t.step_x_m - 2.0 * kFarHalfExtent_m, t.step_x_m, t.step_height_m, 0.0);
        }
        break;
      case Terrain::Type::kStairs: {
        // The lowest level is the plane; every higher level a slab down to it.
        const double bottom_m = std::min(0.0, t.stairs_count * t.riser_m);
        add_plane(bottom_m);
        if (t.riser_m < 0.0) add_slab(t.stairs_x_m - 2.0 * kFarHalfExtent_m, t.stairs_x_m, bottom_m, 0.0);
        for (int k = 1; k <= t.stairs_count; ++k) {
          const double from_m = t.stairs_x_m + (k - 1) * t.tread_m;
          const double to_m = k == t.stairs_count ? from_m + 2.0 * kFarHalfExtent_m : from_m + t.tread_m;
          if (k * t.riser_m > bottom_m) add_slab(from_m, to_m, bottom_m, k * t.riser_m);
        }
        break;
      }
      case Terrain::Type::kSlope: {
        const double rise_m = slope_rise_m(t);
        const double bottom_m = std::min(0.0, rise_m);
        const double end_x_m = t.slope_x_m + t.slope_length_m;
        add_plane(bottom_m);
        if (rise_m > 0.0) add_slab(end_x_m, end_x_m + 2.0 * kFarHalfExtent_m, 0.0, rise_m);
        if (rise_m < 0.0) add_slab(t.slope_x_m - 2.0 * kFarHalfExtent_m, t.slope_x_m, rise_m, 0.0);
        if (rise_m == 0.0) break;
        // The incline: a box whose top face is the slope between its two levels. Its ends
        // are square to the slope, so they reach into the upper level's slab or below the plane.
        const double angle_rad = std::atan2(rise_m, t.slope_length_m);
        const double along_m = std::hypot(t.slope_length_m, rise_m);
        const btVector3 normal(-std::sin(angle_rad), 0.0, std::cos(angle_rad));
        const btVector3 middle(t.slope_x_m + t.slope_length_m / 2.0, 0.0, rise_m / 2.0);
        btTransform pose;
        pose.setRotation(btQuaternion(btVector3(0, 1, 0), -angle_rad));
        pose.setOrigin(middle - normal * (kInclineThickness_m / 2.0));
        add(own(std::make_unique<btBoxShape>(btVector3(along_m / 2.0, kFarHalfExtent_m, kInclineThickness_m / 2.0))), pose);
        break;
      }
      case Terrain::Type::kHeightField: {
        const int n = t.grid_points();
        if (n < 2 || t.heights_m.size() != static_cast<std::size_t>(n) * n)
          throw std::invalid_argument("PhysicsOptions::terrain: a height field not built (sim::build_terrain), or under 2 grid points a side");
        height_data = t.heights_m;
        const auto [lo, hi] = std::minmax_element(height_data.begin(), height_data.end());
        auto shape = std::make_unique<btHeightfieldTerrainShape>(n, n, height_data.data(), *lo, *hi, 2, false);
        shape->setLocalScaling(btVector3(t.spacing_m, t.spacing_m, 1.0));
        // Bullet centres the field on its bounding box.
        btTransform pose = identity;
        pose.setOrigin(btVector3(0.0, 0.0, (*lo + *hi) / 2.0));
        add(own(std::move(shape)), pose);
        // Beyond the patch the ground is flat at its border's height, z = 0 (sim/terrain.h):
        // two slabs along +-x over every y, two along +-y between them.
        const double half_x_m = (n - 1) * t.spacing_m / 2.0;
        const double half_y_m = half_x_m;
        const double bottom_m = std::min(*lo, 0.0) - kSurroundDepth_m;
        auto add_box = [&](double x_lo_m, double x_hi_m, double y_lo_m, double y_hi_m) {
          btTransform box_pose = identity;
          box_pose.setOrigin(btVector3((x_lo_m + x_hi_m) / 2.0, (y_lo_m + y_hi_m) / 2.0, bottom_m / 2.0));
          add(own(std::make_unique<btBoxShape>(btVector3((x_hi_m - x_lo_m) / 2.0, (y_hi_m - y_lo_m) / 2.0, -bottom_m / 2.0))),
              box_pose);
        };
        add_box(half_x_m, kFarHalfExtent_m, -kFarHalfExtent_m, kFarHalfExtent_m);
        add_box(-kFarHalfExtent_m, -half_x_m, -kFarHalfExtent_m, kFarHalfExtent_m);
        add_box(-half_x_m, half_x_m, half_y_m, kFarHalfExtent_m);
        add_box(-half_x_m, half_x_m, -kFarHalfExtent_m, -half_y_m);
        break;
      }
    }
  }

  void build_body() {
    const int num_links = static_cast<int>(description.links.size());
    frames.reserve(num_links);
    for (int link = 0; link < num_links; ++link) {
      const LinkDescription& ld = description.links[link];
      const bool root = link == 0;
      const bool movable = !root && description.joints[ld.parent_joint].type != JointDescription::Type::kFixed;
      const bool massless = ld.mass_kg <= 0.0 && ld.inertia_I.isZero();
      frames.push_back(principal_frame(ld, (root && !options.fixed_base) || (movable && massless)));
    }
    for (int j = 0; j < static_cast<int>(description.joints.size()); ++j)
      if (description.joints[j].type != JointDescription::Type::kFixed) movable.push_back(j);

    const PrincipalFrame& base = frames[0];
    body = std::make_unique<btMultiBody>(num_links - 1, base.mass, bt(base.inertia_diag), options.fixed_base, false);
    for (int link = 1; link < num_links; ++link) {
      const LinkDescription& ld = description.links[link];
      const JointDescription& jd = description.joints[ld.parent_joint];
      const PrincipalFrame& pf = frames[link];
      const PrincipalFrame& parent = frames[jd.parent_link];
      // Pivot offsets and rotation between the parent's and this link's Bullet frames at q = 0.
      const Eigen::Isometry3d T_parentB_J = parent.T_LB.inverse() * jd.T_PJ;
      const Eigen::Isometry3d T_B_J = pf.T_LB.inverse();
      const Quat rot_parent_to_this = Quat(T_B_J.linear()) * Quat(T_parentB_J.linear()).conjugate();
      const Vec3 parent_com_to_pivot = T_parentB_J.translation();
      const Vec3 pivot_to_com = pf.T_LB.linear().transpose() * pf.T_LB.translation();
      const int parent_index = bullet_link(jd.parent_link);
      if (jd.type == JointDescription::Type::kFixed) {
        body->setupFixed(bullet_link(link), pf.mass, bt(pf.inertia_diag), parent_index, bt(rot_parent_to_this),
                         bt(parent_com_to_pivot), bt(pivot_to_com));
      } else {
        const Vec3 axis_B = T_B_J.linear() * jd.axis_J;
        body->setupRevolute(bullet_link(link), pf.mass, bt(pf.inertia_diag), parent_index, bt(rot_parent_to_this),
                            bt(axis_B), bt(parent_com_to_pivot), bt(pivot_to_com), true);
      }
    }
    body->finalizeMultiDof();
    body->setCanSleep(false);
    body->setHasSelfCollision(false);
    body->setUseGyroTerm(true);
    body->setLinearDamping(0.0);
    body->setAngularDamping(0.0);
    // Bullet clamps every coordinate rate at 100 by default, which would hide an
    // exploding simulation from the divergence check; keep only a far bound.
    body->setMaxCoordinateVelocity(kMaxCoordinateVelocity);
    world->addMultiBody(body.get());

    colliders.resize(num_links);
    for (int link = 0; link < num_links; ++link) attach_collider(link);

    tau = Eigen::VectorXd::Zero(static_cast<int>(movable.size()));
    last_tau = tau;
    for (int j = 0; j < static_cast<int>(movable.size()); ++j) {
      const JointDescription& jd = description.joints[movable[j]];
      if (jd.has_position_limits) set_limits(j, jd.lower_rad, jd.upper_rad);
    }
  }

  void attach_collider(int link) {
    const LinkDescription& ld = description.links[link];
    const bool is_foot = std::find(options.foot_links.begin(), options.foot_links.end(), link) != options.foot_links.end();
    if (ld.collisions.empty() || (options.feet_only_collision && !is_foot)) return;
    auto compound = std::make_unique<btCompoundShape>();
    const Eigen::Isometry3d T_BL = frames[link].T_LB.inverse();
    for (const Shape& s : ld.collisions) compound->addChildShape(bt(Eigen::Isometry3d(T_BL * s.T_LS)), make_shape(s));
    btCollisionShape* shape = own(std::move(compound));
    auto collider = std::make_unique<btMultiBodyLinkCollider>(body.get(), bullet_link(link));
    collider->setCollisionShape(shape);
    if (is_foot) {
      const ContactParams& c = options.foot_contact;
      collider->setFriction(c.friction);
      collider->setSpinningFriction(c.spinning_friction);
      if (c.stiffness_N_per_m > 0.0) collider->setContactStiffnessAndDamping(c.stiffness_N_per_m, c.damping_Ns_per_m);
    } else {
      collider->setFriction(options.link_friction);
    }
    world->addCollisionObject(collider.get(), kRobotGroup, kGroundGroup);
    if (link == 0) {
      body->setBaseCollider(collider.get());
    } else {
      body->getLink(bullet_link(link)).m_collider = collider.get();
    }
    colliders[link] = std::move(collider);
  }

  void set_limits(int joint, double lower, double upper) {
    const int key = joint;
    if (auto it = limits.find(key); it != limits.end()) {
      world->removeMultiBodyConstraint(it->second.get());
      limits.erase(it);
    }
    auto c = std::make_unique<btMultiBodyJointLimitConstraint>(body.get(), joint_link(joint), lower, upper);
    world->addMultiBodyConstraint(c.get());
    limits[key] = std::move(c);
  }

  // Forgets every contact point the dispatcher keeps between steps, so the next
  // step's contacts come from the restored pose alone (set_state).
  void clear_contact_caches() {
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) dispatcher->getManifoldByIndexInternal(i)->clearManifold();
  }

  void sync_transforms() {
    btAlignedObjectArray<btQuaternion> world_to_local;
    btAlignedObjectArray<btVector3> local_origin;
    body->updateCollisionObjectWorldTransforms(world_to_local, local_origin);
  }

  Eigen::Isometry3d bullet_frame_pose(int link) const {
    if (link == 0) return eig(body->getBaseWorldTransform());
    const int b = bullet_link(link);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = eig(body->localPosToWorld(b, btVector3(0, 0, 0)));
    // localFrameToWorld gives the link's rotation: world_to_local is stored inverted.
    const btMatrix3x3 R = body->localFrameToWorld(b, btMatrix3x3::getIdentity());
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[r][c];
    return T;
  }
};

PhysicsWorld::PhysicsWorld(const RobotDescription& description, const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.description = description;
  m.options = options;
  if (description.links.empty()) throw input_error(description.source.string(), "urdf", "no links");
  // Bullet's default pools (4096 manifolds and algorithms, ~7 MB touched at construction) were most of a
  // sweep point's set-up (issue 25); a robot on terrain uses a few dozen, and past the pool Bullet allocates.
  constexpr int kCollisionPoolSize = 256;
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = kCollisionPoolSize;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = kCollisionPoolSize;
  m.collision_config = std::make_unique<btDefaultCollisionConfiguration>(pools);
  m.dispatcher = std::make_unique<btCollisionDispatcher>(m.collision_config.get());
  m.broadphase = std::make_unique<btDbvtBroadphase>();
  m.solver = std::make_unique<btMultiBodyConstraintSolver>();
  m.world = std::make_unique<btMultiBodyDynamicsWorld>(m.dispatcher.get(), m.broadphase.get(), m.solver.get(),
                                                        m.collision_config.get());
  m.world->setGravity(bt(options.gravity_W));
  m.world->getSolverInfo().m_numIterations = options.solver_iterations;
  m.world->getSolverInfo().m_leastSquaresResidualThreshold = options.solver_residual_threshold;
  // Split impulse leaves multibody joint-limit penetration uncorrected (measured: a knee
  // driven at 20 N m stayed 0.07 rad past its limit); Baumgarte correction holds it.
  m.world->getSolverInfo().m_splitImpulse = false;
  m.build_ground();
  m.build_body();
  reset(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(num_joints()));
}

PhysicsWorld::~PhysicsWorld() {
  Impl& m = *impl_;
  for (auto& [joint, c] : m.limits) m.world->removeMultiBodyConstraint(c.get());
  for (auto& c : m.colliders)
    if (c) m.world->removeCollisionObject(c.get());
  for (auto& g : m.ground_objects) m.world->removeCollisionObject(g.get());
  if (m.body) m.world->removeMultiBody(m.body.get());
}

const RobotDescription& PhysicsWorld::description() const { return impl_->description; }
double PhysicsWorld::dt_s() const { return impl_->options.dt_s; }
const PhysicsOptions& PhysicsWorld::options() const { return impl_->options; }
double PhysicsWorld::time_s() const { return impl_->time_s; }
int PhysicsWorld::num_joints() const { return static_cast<int>(impl_->movable.size()); }

int PhysicsWorld::joint_index(const std::string& joint_name) const {
  for (int j = 0; j < num_joints(); ++j)
    if (impl_->description.joints[impl_->movable[j]].name == joint_name) return j;
  return -1;
}

const std::string& PhysicsWorld::joint_name(int joint) const {
  return impl_->description.joints[impl_->movable[joint]].name;
}

void PhysicsWorld::set_position_limits(int joint, double lower_rad, double upper_rad) {
  impl_->set_limits(joint, lower_rad, upper_rad);
}

void PhysicsWorld::reset(const Eigen::Isometry3d& T_WB, const Eigen::VectorXd& q) {
  Impl& m = *impl_;
  m.body->setBaseWorldTransform(bt(Eigen::Isometry3d(T_WB * m.frames[0].T_LB)));
  m.body->setBaseVel(btVector3(0, 0, 0));
  m.body->setBaseOmega(btVector3(0, 0, 0));
  for (int j = 0; j < num_joints(); ++j) {
    m.body->setJointPos(m.joint_link(j), q[j]);
    m.body->setJointVel(m.joint_link(j), 0.0);
  }
  m.sync_transforms();
}

void PhysicsWorld::set_joint_velocities(const Eigen::VectorXd& qd) {
  for (int j = 0; j < num_joints(); ++j) impl_->body->setJointVel(impl_->joint_link(j), qd[j]);
}

void PhysicsWorld::set_state(double time_s, const Eigen::Isometry3d& T_WB, const Vec3& v_W, const Vec3& omega_W,
                             const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  Impl& m = *impl_;
  const int n = num_joints();
  if (q.size() != n || qd.size() != n)
    throw std::invalid_argument("PhysicsWorld::set_state: " + std::to_string(q.size()) + " joint angles and " +
                                std::to_string(qd.size()) + " rates; expected " + std::to_string(n) + " each");
  if (!std::isfinite(time_s) || !T_WB.matrix().allFinite() || !v_W.allFinite() || !omega_W.allFinite() ||
      !q.allFinite() || !qd.allFinite())
    throw std::invalid_argument("PhysicsWorld::set_state: a non-finite value; expected finite time, pose, twist and joints");
  // Bullet's base is the root's principal (COM) frame; its quaternion rotates world into base.
  const Eigen::Isometry3d T_W_com = T_WB * m.frames[0].T_LB;
  m.body->setBasePos(bt(Vec3(T_W_com.translation())));
  m.body->setWorldToBaseRot(bt(Quat(T_W_com.linear()).normalized()).inverse());
  for (int j = 0; j < n; ++j) {
    m.body->setJointPos(m.joint_link(j), q[j]);
    m.body->setJointVel(m.joint_link(j), qd[j]);
  }
  // v_com = v_origin - omega x (origin - com), with the lever arm base_velocity_W() reads back.
  const Vec3 r = base_pose().translation() - m.bullet_frame_pose(0).translation();
  m.body->setBaseOmega(bt(omega_W));
  m.body->setBaseVel(bt(Vec3(v_W - omega_W.cross(r))));
  m.body->clearForcesAndTorques();
  m.body->clearConstraintForces();
  m.tau.setZero();
  m.last_tau.setZero();
  m.time_s = time_s;
  m.sync_transforms();
  m.clear_contact_caches();
}

void PhysicsWorld::set_joint_torques(const Eigen::VectorXd& tau) { impl_->tau = tau; }
void PhysicsWorld::set_joint_torque(int joint, double tau) { impl_->tau[joint] = tau; }

void PhysicsWorld::apply_external_force(int link, const Vec3& force_W, const Vec3& point_W) {
  Impl& m = *impl_;
  const Eigen::Isometry3d T = m.bullet_frame_pose(link);
  const Vec3 torque_W = (point_W - T.translation()).cross(force_W);
  if (link == 0) {
    m.body->addBaseForce(bt(force_W));
    m.body->addBaseTorque(bt(torque_W));
  } else {
    m.body->addLinkForce(Impl::bullet_link(link), bt(force_W));
    m.body->addLinkTorque(Impl::bullet_link(link), bt(torque_W));
  }
}

void PhysicsWorld::step() {
  Impl& m = *impl_;
  for (int j = 0; j < num_joints(); ++j) m.body->addJointTorque(m.joint_link(j), m.tau[j]);
  m.last_tau = m.tau;
  // maxSubSteps = 0: exactly one step of dt, no interpolation.
  m.world->stepSimulation(m.options.dt_s, 0, m.options.dt_s);
  m.tau.setZero();
  m.time_s += m.options.dt_s;
}

Eigen::Isometry3d PhysicsWorld::base_pose() const { return link_pose(0); }

Vec3 PhysicsWorld::base_velocity_W() const {
  const Impl& m = *impl_;
  const Vec3 v_com = eig(m.body->getBaseVel());
  const Eigen::Isometry3d T_com = m.bullet_frame_pose(0);
  const Vec3 r = base_pose().translation() - T_com.translation();
  return v_com + base_omega_W().cross(r);
}

Vec3 PhysicsWorld::base_omega_W() const { return eig(impl_->body->getBaseOmega()); }

Eigen::VectorXd PhysicsWorld::joint_positions() const {
  Eigen::VectorXd q(num_joints());
  for (int j = 0; j < num_joints(); ++j) q[j] = impl_->body->getJointPos(impl_->joint_link(j));
  return q;
}

Eigen::VectorXd PhysicsWorld::joint_velocities() const {
  Eigen::VectorXd qd(num_joints());
  for (int j = 0; j < num_joints(); ++j) qd[j] = impl_->body->getJointVel(impl_->joint_link(j));
  return qd;
}

Eigen::VectorXd PhysicsWorld::applied_torques() const { return impl_->last_tau; }

double PhysicsWorld::joint_position(int joint) const { return impl_->body->getJointPos(impl_->joint_link(joint)); }
double PhysicsWorld::joint_velocity(int joint) const { return impl_->body->getJointVel(impl_->joint_link(joint)); }
double PhysicsWorld::applied_torque(int joint) const { return impl_->last_tau[joint]; }

Eigen::Isometry3d PhysicsWorld::link_pose(int link) const {
  return impl_->bullet_frame_pose(link) * impl_->frames[link].T_LB.inverse();
}

Vec3 PhysicsWorld::link_position(int link) const {
  const Impl& m = *impl_;
  // A link whose frame origin is its Bullet frame's (a foot with its inertia at
  // its origin) is where that frame is: no rotation needed, and R 0 + o = o exactly.
  if (link != 0 && m.frames[link].T_LB.translation().isZero(0.0))
    return eig(m.body->localPosToWorld(Impl::bullet_link(link), btVector3(0, 0, 0)));
  return link_pose(link).translation();
}

GroundContact PhysicsWorld::ground_contact(int link) const {
  const Impl& m = *impl_;
  GroundContact out;
  const btCollisionObject* collider = m.colliders[link].get();
  if (!collider) return out;
  double weight = 0.0;
  Vec3 weighted_point = Vec3::Zero();
  const int n = m.dispatcher->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* manifold = m.dispatcher->getManifoldByIndexInternal(i);
    const bool link_is_a = manifold->getBody0() == collider;
    if (!link_is_a && manifold->getBody1() != collider) continue;
    const btCollisionObject* other = link_is_a ? manifold->getBody1() : manifold->getBody0();
    if (btMultiBodyLinkCollider::upcast(other)) continue;  // only the ground
    // Bullet's impulses act on body A along the normal (B towards A) and friction directions.
    const double sign = link_is_a ? 1.0 : -1.0;
    for (int p = 0; p < manifold->getNumContacts(); ++p) {
      const btManifoldPoint& pt = manifold->getContactPoint(p);
      if (pt.m_appliedImpulse <= 0.0) continue;
      const Vec3 impulse = eig(pt.m_normalWorldOnB) * pt.m_appliedImpulse +
                           eig(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                           eig(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2;
      out.force_W += sign * impulse / m.options.dt_s;
      weighted_point += pt.m_appliedImpulse * eig(pt.getPositionWorldOnB());
      weight += pt.m_appliedImpulse;
      out.touching = true;
    }
  }
  if (weight > 0.0) out.point_W = weighted_point / weight;
  return out;
}

double PhysicsWorld::terrain_height(double x_m, double y_m) const {
  return sim::terrain_height(impl_->options.terrain, x_m, y_m);
}

Eigen::VectorXd PhysicsWorld::forward_dynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                               const Eigen::VectorXd& tau) {
  Impl& m = *impl_;
  if (!m.options.fixed_base) throw std::logic_error("PhysicsWorld::forward_dynamics needs a fixed base");
  btMultiBody& b = *m.body;
  const int n = num_joints();
  const Eigen::VectorXd q0 = joint_positions();
  const Eigen::VectorXd qd0 = joint_velocities();
  for (int j = 0; j < n; ++j) {
    b.setJointPos(m.joint_link(j), q[j]);
    b.setJointVel(m.joint_link(j), qd[j]);
  }
  b.clearForcesAndTorques();
  // Gravity as btMultiBodyDynamicsWorld applies it: m g on every body.
  const btVector3 g = bt(m.options.gravity_W);
  b.addBaseForce(g * b.getBaseMass());
  for (int l = 0; l < b.getNumLinks(); ++l) b.addLinkForce(l, g * b.getLinkMass(l));
  for (int j = 0; j < n; ++j) b.addJointTorque(m.joint_link(j), tau[j]);
  // With dt = 1 the velocity update equals the acceleration; lift the velocity clamp meanwhile.
  const double saved_max_velocity = b.getMaxCoordinateVelocity();
  b.setMaxCoordinateVelocity(1e300);
  btAlignedObjectArray<btScalar> scratch_r;
  btAlignedObjectArray<btVector3> scratch_v;
  btAlignedObjectArray<btMatrix3x3> scratch_m;
  b.computeAccelerationsArticulatedBodyAlgorithmMultiDof(1.0, scratch_r, scratch_v, scratch_m, false, false, false);
  Eigen::VectorXd qdd(n);
  for (int j = 0; j < n; ++j) qdd[j] = b.getJointVel(m.joint_link(j)) - qd[j];
  b.setMaxCoordinateVelocity(saved_max_velocity);
  b.clearForcesAndTorques();
  for (int j = 0; j < n; ++j) {
    b.setJointPos(m.joint_link(j), q0[j]);
    b.setJointVel(m.joint_link(j), qd0[j]);
  }
  m.sync_transforms();
  return qdd;
}

Eigen::MatrixXd PhysicsWorld::mass_matrix(const Eigen::VectorXd& q) {
  const int n = num_joints();
  const Vec3 g = impl_->options.gravity_W;
  impl_->options.gravity_W.setZero();
  Eigen::MatrixXd M_inv(n, n);
  for (int j = 0; j < n; ++j)
    M_inv.col(j) = forward_dynamics(q, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Unit(n, j));
  impl_->options.gravity_W = g;
  return M_inv.inverse();
}

Eigen::VectorXd PhysicsWorld::bias_forces(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const int n = num_joints();
  return -mass_matrix(q) * forward_dynamics(q, qd, Eigen::VectorXd::Zero(n));
}

}  // namespace quadsim::sim
