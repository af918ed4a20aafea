#include "harness/world.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "harness/impact.h"
#include "robot_model/kinematics.h"
#include "robot_model/leg_ik.h"

namespace kickbench::harness {
namespace {

// Collision groups: robot links touch the floor and the ball, never each other.
constexpr int kFloorGroup = 1 << 0;
constexpr int kRobotGroup = 1 << 1;
constexpr int kBallGroup = 1 << 2;
constexpr double kShapeMargin = 0.001;  // m; Bullet's 0.04 default exceeds the sole's half height

btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d ToEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btMatrix3x3 ToBtMatrix(const Eigen::Matrix3d& R) {
  return btMatrix3x3(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                     R(2, 2));
}
Eigen::Matrix3d ToEigen(const btMatrix3x3& m) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m[r][c];
  return R;
}
btTransform ToBt(const Eigen::Isometry3d& X) { return btTransform(ToBtMatrix(X.linear()), ToBt(Eigen::Vector3d(X.translation()))); }
Eigen::Isometry3d ToEigen(const btTransform& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = ToEigen(t.getBasis());
  X.translation() = ToEigen(t.getOrigin());
  return X;
}
btQuaternion ToBtQuat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}

// The Bullet body frame of a link: origin at the centre of mass, axes along the principal
// axes of inertia (Bullet wants a diagonal inertia). X_LB is that frame in the link frame.
struct InertialFrame {
  Eigen::Isometry3d X_LB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d principal = Eigen::Vector3d::Zero();
};

InertialFrame PrincipalFrame(const Eigen::Vector3d& p_LCom, const Eigen::Matrix3d& I_Com) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I_Com);
  Eigen::Matrix3d R = eig.eigenvectors();
  if (R.determinant() < 0) R.col(2) *= -1.0;
  InertialFrame f;
  f.X_LB.linear() = R;
  f.X_LB.translation() = p_LCom;
  f.principal = eig.eigenvalues();
  return f;
}

// Bullet's Dantzig LCP solver keeps its error flag in a global (btDantzigLCP.cpp, s_error):
// solves from different worlds are serialised so that threads cannot see each other's flag.
std::mutex& DantzigMutex() {
  static std::mutex m;
  return m;
}

class SerialDantzigSolver : public btDantzigSolver {
 public:
  bool solveMLCP(const btMatrixXu& A, const btVectorXu& b, btVectorXu& x, const btVectorXu& lo,
                 const btVectorXu& hi, const btAlignedObjectArray<int>& limitDependency, int numIterations,
                 bool useSparsity) override {
    std::lock_guard<std::mutex> lock(DantzigMutex());
    return btDantzigSolver::solveMLCP(A, b, x, lo, hi, limitDependency, numIterations, useSparsity);
  }
};

// The regularised factorisation of G = J Minv J^T (see UpdateServos).
Eigen::LDLT<Eigen::MatrixXd> FactorHeld(const Eigen::MatrixXd& J, const Eigen::MatrixXd& U) {
  Eigen::MatrixXd G = J * U;
  G = 0.5 * (G + G.transpose());
  // Redundant points (four corners of a sole for its three constrained directions) make G
  // singular; a regularisation far below its scale keeps the solve finite.
  G.diagonal().array() += 1e-9 * G.diagonal().maxCoeff();
  return Eigen::LDLT<Eigen::MatrixXd>(G);
}

}  // namespace

struct SimWorld::Bullet {
  std::unique_ptr<btDefaultCollisionConfiguration> collision_config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMLCPSolverInterface> lcp;  // ContactSolver::kDantzig only
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btRigidBody> floor;
  std::unique_ptr<btMultiBody> robot;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> robot_colliders;
  std::vector<InertialFrame> frames;  // per link (link 0 = torso = Bullet base)
  std::unique_ptr<btMultiBody> ball;
  std::unique_ptr<btMultiBodyLinkCollider> ball_collider;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  // Scratch of the articulated-body passes, contact Jacobians and unit responses (the
  // dc_motor servo's inverse mass matrix, the impulse impact).
  btAlignedObjectArray<btScalar> aba_r;
  btAlignedObjectArray<btVector3> aba_v;
  btAlignedObjectArray<btMatrix3x3> aba_m;
  std::vector<btScalar> unit_force, response;
  // The robot's floor contact points of the last physics step (Bullet link, point on the
  // robot, world frame): the dc_motor servo holds them fixed in its implicit solve.
  struct FloorContact {
    int link;
    btVector3 point;
  };
  std::vector<FloorContact> floor_contacts;
  std::vector<btScalar> jacobian;
  std::vector<btScalar> pre_step_velocity;  // the robot's generalised velocity before the step
  // Actuation::kMotorConstraint only: one velocity constraint per joint.
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;

  ~Bullet() {
    if (!world) return;
    if (ball) world->removeMultiBody(ball.get());
    if (ball_collider) world->removeCollisionObject(ball_collider.get());
    for (auto& m : motors) world->removeMultiBodyConstraint(m.get());
    if (robot) world->removeMultiBody(robot.get());
    for (auto& c : robot_colliders) world->removeCollisionObject(c.get());
    if (floor) world->removeRigidBody(floor.get());
  }
};

SimWorld::SimWorld(const robot_model::RobotModel& model, const WorldConfig& config, uint64_t seed,
                   const std::vector<JointVariation>& variation)
    : model_(model),
      config_(config),
      servo_(MakeServoParams(model, variation)),
      delay_line_(
          [&] {
            std::vector<int> d(model.num_joints(), model.actuation().delay_cycles);
            for (size_t j = 0; j < variation.size(); ++j) {
              if (variation[j].delay_cycles > 0) d[j] = variation[j].delay_cycles;
            }
            for (size_t j = 0; j < config.effects.joints.size(); ++j) d[j] += config.effects.joints[j].extra_delay_cycles;
            return d;
          }(),
          model.ZeroConfiguration()),
      targets_(model.ZeroConfiguration()),
      bt_(std::make_unique<Bullet>()),
      encoder_rng_(DeriveSeed(seed, "encoder")),
      imu_rng_(DeriveSeed(seed, "imu")) {
  const double ratio = model.actuation().control_period / config.physics_step;
  steps_per_cycle_ = static_cast<int>(std::lround(ratio));
  if (steps_per_cycle_ < 1 || std::abs(ratio - steps_per_cycle_) > 1e-9) {
    throw std::invalid_argument("world: the control period must be a whole number of physics steps");
  }
  if (config.mirrored_noise) noise_mirror_ = robot_model::JointMirrorMap(model);
  if (config.rotor_inertia_on_joint && config.actuation != Actuation::kDcMotor) {
    throw std::invalid_argument("world: rotor inertia on its joint needs the dc_motor actuation");
  }
  const std::vector<JointEffects>& joint_effects = config.effects.joints;
  if (!joint_effects.empty() && static_cast<int>(joint_effects.size()) != model.num_joints()) {
    throw std::invalid_argument("world: joint effects need one entry per joint");
  }
  for (size_t j = 0; j < joint_effects.size(); ++j) {
    const JointEffects& e = joint_effects[j];
    if ((e.coulomb_friction_N_m > 0 || e.viscous_friction_N_m_s > 0) && config.actuation != Actuation::kDcMotor) {
      throw std::invalid_argument("world: the joint friction effects need the dc_motor actuation");
    }
    servo_[j].velocity_limit *= e.velocity_limit_scale;
    servo_[j].torque_limit *= e.torque_limit_scale;
  }
  extremes_.max_abs_torque = Eigen::VectorXd::Zero(model.num_joints());
  speed_filter_ = Eigen::VectorXd::Zero(model.num_joints());
  applied_torque_ = Eigen::VectorXd::Zero(model.num_joints());
  inverse_mass_ = Eigen::MatrixXd::Zero(model.num_joints(), model.num_joints());
  armature_.resize(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    armature_[j] = model.joints()[j].actuator.armature * (j < static_cast<int>(variation.size()) ? variation[j].armature_scale : 1.0);
  }
  joint_force_response_ = Eigen::MatrixXd::Zero(6 + model.num_joints(), model.num_joints());
  extremes_.max_abs_velocity = Eigen::VectorXd::Zero(model.num_joints());

  Bullet& b = *bt_;
  b.collision_config = std::make_unique<btDefaultCollisionConfiguration>();
  b.dispatcher = std::make_unique<btCollisionDispatcher>(b.collision_config.get());
  b.broadphase = std::make_unique<btDbvtBroadphase>();
  if (config.solver == ContactSolver::kDantzig) {
    b.lcp = std::make_unique<SerialDantzigSolver>();
    b.solver = std::make_unique<btMultiBodyMLCPConstraintSolver>(b.lcp.get());
  } else {
    b.solver = std::make_unique<btMultiBodyConstraintSolver>();
  }
  b.world = std::make_unique<btMultiBodyDynamicsWorld>(b.dispatcher.get(), b.broadphase.get(),
                                                       b.solver.get(), b.collision_config.get());
  b.world->setGravity(btVector3(0, 0, -config.gravity));
  b.world->getSolverInfo().m_numIterations = config.solver_iterations;
  b.world->getDispatchInfo().m_deterministicOverlappingPairs = true;

  // The field: a static plane z = 0.
  b.shapes.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0));
  btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, b.shapes.back().get());
  b.floor = std::make_unique<btRigidBody>(info);
  b.floor->setFriction(config.floor_friction);
  b.floor->setRollingFriction(0.0);
  // Restitution combines by product: the floor's 0 makes every floor contact inelastic; the
  // robot links' 1.0 (sidecar) makes the ball's own value the foot-ball restitution.
  b.floor->setRestitution(0.0);
  b.world->addRigidBody(b.floor.get(), kFloorGroup, kRobotGroup | kBallGroup);

  BuildRobot();
  if (config.with_ball) BuildBall();
}

SimWorld::~SimWorld() = default;

void SimWorld::BuildRobot() {
  Bullet& b = *bt_;
  const int n = model_.num_joints();
  b.frames.resize(model_.num_links());
  for (int i = 0; i < model_.num_links(); ++i) {
    const robot_model::Link& link = model_.links()[i];
    Eigen::Matrix3d I = link.I_Com;
    if (link.parent_joint >= 0 && !config_.rotor_inertia_on_joint) {
      // Reflected rotor inertia about the joint axis (Bullet has no armature term), here in the
      // child link's inertia (so it also resists an ancestor joint with a parallel axis); with
      // rotor_inertia_on_joint the servo puts it on its own joint (UpdateServos).
      const robot_model::Joint& joint = model_.joints()[link.parent_joint];
      I += armature_[link.parent_joint] * joint.axis * joint.axis.transpose();
    }
    b.frames[i] = PrincipalFrame(link.p_LCom, I);
  }
  const robot_model::Link& torso = model_.links()[0];
  double torso_mass = torso.mass;
  if (config_.effects.torso_extra_mass_kg > 0) {
    // The torso_mass effect: a point mass dm at p, combined with the torso's mass m0 (centre c0,
    // inertia I0) by the parallel-axis theorem about the new centre c.
    const double dm = config_.effects.torso_extra_mass_kg;
    const Eigen::Vector3d& p = config_.effects.p_TExtraMass;
    const Eigen::Vector3d c = (torso.mass * torso.p_LCom + dm * p) / (torso.mass + dm);
    auto shift = [](const Eigen::Vector3d& r) {
      return Eigen::Matrix3d(r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
    };
    const Eigen::Matrix3d I = torso.I_Com + torso.mass * shift(torso.p_LCom - c) + dm * shift(p - c);
    b.frames[0] = PrincipalFrame(c, I);
    torso_mass += dm;
  }
  b.robot = std::make_unique<btMultiBody>(n, torso_mass, ToBt(b.frames[0].principal),
                                          config_.fixed_base, /*canSleep=*/false);
  for (int j = 0; j < n; ++j) {
    const robot_model::Joint& joint = model_.joints()[j];
    const InertialFrame& fp = b.frames[joint.parent_link];
    const InertialFrame& fc = b.frames[joint.child_link];
    const Eigen::Matrix3d R_BpBc =
        fp.X_LB.linear().transpose() * joint.X_PJ.linear() * fc.X_LB.linear();
    const Eigen::Vector3d parent_com_to_pivot =
        fp.X_LB.linear().transpose() * (joint.X_PJ.translation() - fp.X_LB.translation());
    const Eigen::Vector3d pivot_to_com = fc.X_LB.linear().transpose() * fc.X_LB.translation();
    const Eigen::Vector3d axis = fc.X_LB.linear().transpose() * joint.axis;
    // Bullet's link index = our joint index; its parent = the parent link's joint (-1: base).
    const int parent = model_.links()[joint.parent_link].parent_joint;
    b.robot->setupRevolute(j, model_.links()[joint.child_link].mass, ToBt(fc.principal), parent,
                           ToBtQuat(R_BpBc.transpose()), ToBt(axis), ToBt(parent_com_to_pivot),
                           ToBt(pivot_to_com), /*disableParentCollision=*/true);
  }
  b.robot->finalizeMultiDof();
  b.robot->setLinearDamping(0.0);
  b.robot->setAngularDamping(0.0);
  b.robot->setMaxCoordinateVelocity(1000.0);
  b.robot->setHasSelfCollision(false);
  b.world->addMultiBody(b.robot.get());
  b.unit_force.assign(6 + n, 0.0);
  b.response.assign(6 + n, 0.0);
  if (config_.actuation == Actuation::kMotorConstraint) {
    for (int j = 0; j < n; ++j) {
      b.motors.push_back(std::make_unique<btMultiBodyJointMotor>(
          b.robot.get(), j, 0.0, servo_[j].torque_limit * config_.physics_step));
      b.motors.back()->setPositionTarget(0.0, 0.0);  // speed servo only: no position term
      b.motors.back()->finalizeMultiDof();  // allocates the applied-impulse storage
      b.world->addMultiBodyConstraint(b.motors.back().get());
    }
  }

  // Colliders: one compound per link, shapes placed in the link's Bullet (inertial) frame.
  const robot_model::ContactParams& contact = model_.contact();
  std::vector<bool> is_foot(model_.num_links(), false);  // the AnkleRoll children
  for (robot_model::Side side : {robot_model::Side::kLeft, robot_model::Side::kRight}) {
    is_foot[model_.joints()[robot_model::GetLegGeometry(model_, side).joint_index[5]].child_link] = true;
  }
  for (int i = 0; i < model_.num_links(); ++i) {
    const robot_model::Link& link = model_.links()[i];
    // Every link gets a collider: Bullet assigns a joint motor to the simulation island of its
    // links' colliders and silently skips motors between two links without one. Links
    // without floor shapes get a tiny sphere that collides with nothing. Bullet sees the
    // floor shapes only (the ball's impulse, ResolveBallImpact, uses the ball shapes; with
    // Bullet's ball contact, BallParams::impulse_impact = false, the ball meets the floor
    // shapes).
    const bool touches = std::any_of(link.collisions.begin(), link.collisions.end(),
                                     [](const robot_model::CollisionShape& s) { return s.TouchesFloor(); });
    auto compound = std::make_unique<btCompoundShape>();
    if (!touches) {
      auto dot = std::make_unique<btSphereShape>(0.001);
      compound->addChildShape(btTransform::getIdentity(), dot.get());
      b.shapes.push_back(std::move(dot));
    }
    for (const robot_model::CollisionShape& s : link.collisions) {
      if (!s.TouchesFloor()) continue;
      std::unique_ptr<btCollisionShape> shape;
      switch (s.type) {
        case robot_model::CollisionShape::Type::kBox:
          shape = std::make_unique<btBoxShape>(ToBt(Eigen::Vector3d(s.box_size / 2)));
          break;
        case robot_model::CollisionShape::Type::kSphere:
          shape = std::make_unique<btSphereShape>(s.radius);
          break;
        case robot_model::CollisionShape::Type::kCylinder:
          shape = std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, s.length / 2));
          break;
      }
      if (s.type != robot_model::CollisionShape::Type::kSphere) shape->setMargin(kShapeMargin);
      compound->addChildShape(ToBt(b.frames[i].X_LB.inverse() * s.X_LS), shape.get());
      b.shapes.push_back(std::move(shape));
    }
    const int bullet_link = i == 0 ? -1 : link.parent_joint;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(b.robot.get(), bullet_link);
    collider->setCollisionShape(compound.get());
    const double foot_friction = config_.foot_friction >= 0 ? config_.foot_friction : contact.foot_friction;
    collider->setFriction(is_foot[i] ? foot_friction : contact.link_friction);
    collider->setRestitution(contact.restitution);
    collider->setRollingFriction(0.0);
    b.shapes.push_back(std::move(compound));
    const bool bullet_ball_contact = config_.ball_robot_contact && !config_.ball.impulse_impact;
    const int robot_mask = kFloorGroup | (bullet_ball_contact ? kBallGroup : 0);
    b.world->addCollisionObject(collider.get(), touches ? kRobotGroup : 0, touches ? robot_mask : 0);
    if (bullet_link < 0) {
      b.robot->setBaseCollider(collider.get());
    } else {
      b.robot->getLink(bullet_link).m_collider = collider.get();
    }
    b.robot_colliders.push_back(std::move(collider));
  }
  PlaceRobot(Eigen::Isometry3d::Identity(), model_.ZeroConfiguration());
}

void SimWorld::BuildBall() {
  Bullet& b = *bt_;
  const BallParams& p = config_.ball;
  const double I = p.inertia_factor * p.mass * p.radius * p.radius;
  b.ball = std::make_unique<btMultiBody>(0, p.mass, btVector3(I, I, I), false, false);
  b.ball->finalizeMultiDof();
  b.ball->setLinearDamping(0.0);
  b.ball->setAngularDamping(0.0);
  b.ball->setMaxCoordinateVelocity(1e4);  // the default 100 rad/s caps rolling at 3.25 m/s
  b.world->addMultiBody(b.ball.get());
  b.shapes.push_back(std::make_unique<btSphereShape>(p.radius));
  b.ball_collider = std::make_unique<btMultiBodyLinkCollider>(b.ball.get(), -1);
  b.ball_collider->setCollisionShape(b.shapes.back().get());
  b.ball_collider->setFriction(p.friction);
  if (p.contact_stiffness > 0) {
    // A damped spring of stiffness k on the ball's mass m rebounds with e = exp(-zeta pi /
    // sqrt(1 - zeta^2)): zeta = -ln e / sqrt(pi^2 + ln^2 e), damping 2 zeta sqrt(k m).
    const double ln_e = std::log(std::max(p.restitution, 1e-6));
    const double zeta = -ln_e / std::sqrt(M_PI * M_PI + ln_e * ln_e);
    b.ball_collider->setContactStiffnessAndDamping(p.contact_stiffness,
                                                   2.0 * zeta * std::sqrt(p.contact_stiffness * p.mass));
    b.ball_collider->setRestitution(0.0);
  } else {
    b.ball_collider->setRestitution(p.restitution);
  }
  // Rolling resistance torque mu_r N gives a = mu_r g / (r (1 + k)) (docs/harness.md); the
  // combined coefficient is rf_ball * friction_floor + rf_floor * friction_ball, rf_floor = 0.
  b.ball_collider->setRollingFriction(p.rolling_deceleration * p.radius * (1 + p.inertia_factor) /
                                      (config_.gravity * config_.floor_friction));
  b.world->addCollisionObject(b.ball_collider.get(), kBallGroup,
                              kFloorGroup |
                                  (config_.ball_robot_contact && !p.impulse_impact ? kRobotGroup : 0));
  b.ball->setBaseCollider(b.ball_collider.get());
  PlaceBall(Eigen::Vector3d(10.0, 10.0, p.radius));
}

void SimWorld::PlaceRobot(const Eigen::Isometry3d& X_WT, const Eigen::VectorXd& q_in) {
  Bullet& b = *bt_;
  const Eigen::VectorXd q = model_.EnforceCoupling(q_in);
  b.robot->setBaseWorldTransform(ToBt(X_WT * b.frames[0].X_LB));
  b.robot->setBaseVel(btVector3(0, 0, 0));
  b.robot->setBaseOmega(btVector3(0, 0, 0));
  for (int j = 0; j < model_.num_joints(); ++j) {
    b.robot->setJointPos(j, q[j]);
    b.robot->setJointVel(j, 0.0);
  }
  b.robot->clearForcesAndTorques();
  b.robot->updateCollisionObjectWorldTransforms(b.scratch_q, b.scratch_v);
  delay_line_.Fill(q);
  targets_ = q;
  lagged_target_ = q;
  backlash_target_ = q;
  speed_filter_.setZero();
  impact_ = ImpactRecord{};
  has_last_imu_velocity_ = false;
}

void SimWorld::PlaceRobotStanding(const Eigen::VectorXd& q_in, double yaw,
                                  const Eigen::Vector2d& p_W_xy) {
  const Eigen::VectorXd q = model_.EnforceCoupling(q_in);
  const auto X_TL = robot_model::ComputeLinkPoses(model_, q);
  // Lowest point of the robot's floor shapes (their edge points), in the torso frame.
  double lowest = 0.0;
  for (int i = 0; i < model_.num_links(); ++i) {
    for (const robot_model::CollisionShape& s : model_.links()[i].collisions) {
      if (!s.TouchesFloor()) continue;
      for (const Eigen::Vector3d& p_SEdge : robot_model::ShapeEdgePoints(s)) {
        lowest = std::min(lowest, (X_TL[i] * s.X_LS * p_SEdge).z());
      }
    }
  }
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  X_WT.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WT.translation() = Eigen::Vector3d(p_W_xy.x(), p_W_xy.y(), -lowest);
  PlaceRobot(X_WT, q);
}

void SimWorld::PlaceBall(const Eigen::Vector3d& p_WBall, const Eigen::Vector3d& v_WBall,
                         const Eigen::Vector3d& w_WBall) {
  Bullet& b = *bt_;
  if (!b.ball) throw std::logic_error("world: PlaceBall on a world without a ball");
  impact_ = ImpactRecord{};
  btTransform t;
  t.setIdentity();
  t.setOrigin(ToBt(p_WBall));
  b.ball->setBaseWorldTransform(t);
  b.ball->setBaseVel(ToBt(v_WBall));
  b.ball->setBaseOmega(ToBt(w_WBall));
  b.ball->clearForcesAndTorques();
  b.ball->updateCollisionObjectWorldTransforms(b.scratch_q, b.scratch_v);
}

RobotState SimWorld::robot_state() const {
  const Bullet& b = *bt_;
  RobotState s;
  const Eigen::Isometry3d X_WB = ToEigen(b.robot->getBaseWorldTransform());
  s.X_WT = X_WB * b.frames[0].X_LB.inverse();
  s.w_WT = ToEigen(b.robot->getBaseOmega());
  s.v_WT = ToEigen(b.robot->getBaseVel()) + s.w_WT.cross(s.X_WT.translation() - X_WB.translation());
  s.q.resize(model_.num_joints());
  s.qdot.resize(model_.num_joints());
  for (int j = 0; j < model_.num_joints(); ++j) {
    s.q[j] = b.robot->getJointPos(j);
    s.qdot[j] = b.robot->getJointVel(j);
  }
  return s;
}

BallState SimWorld::ball_state() const {
  const Bullet& b = *bt_;
  BallState s;
  if (!b.ball) return s;
  s.p_WBall = ToEigen(b.ball->getBasePos());
  s.v_WBall = ToEigen(b.ball->getBaseVel());
  s.w_WBall = ToEigen(b.ball->getBaseOmega());
  return s;
}

Eigen::Vector3d SimWorld::ImuPointVelocity() const {
  const Bullet& b = *bt_;
  const Eigen::Isometry3d X_WB = ToEigen(b.robot->getBaseWorldTransform());
  const Eigen::Isometry3d X_WT = X_WB * b.frames[0].X_LB.inverse();
  const Eigen::Vector3d p_WImu = X_WT * model_.imu().p_TImu;
  return ToEigen(b.robot->getBaseVel()) +
         ToEigen(b.robot->getBaseOmega()).cross(p_WImu - X_WB.translation());
}


SensorReading SimWorld::ReadSensors() {
  SensorReading r;
  r.time = time();
  const double res = model_.encoder().resolution();
  const bool noise = config_.sensor_noise;
  r.joint_angles.resize(model_.num_joints());
  Eigen::VectorXd encoder_noise = Eigen::VectorXd::Zero(model_.num_joints());
  if (noise) {
    for (int j = 0; j < model_.num_joints(); ++j) encoder_noise[j] = encoder_rng_.Gaussian(0.0, model_.encoder().noise_sd);
    if (config_.mirrored_noise) encoder_noise = robot_model::MirrorConfiguration(noise_mirror_, encoder_noise);
  }
  for (int j = 0; j < model_.num_joints(); ++j) {
    r.joint_angles[j] = std::round((MeasuredJoint(j) + encoder_noise[j]) / res) * res;
  }
  const RobotState s = robot_state();
  const Eigen::Matrix3d& R_WT = s.X_WT.linear();
  const Eigen::Vector2d rp = RollPitch(R_WT);
  const robot_model::ImuParams& imu = model_.imu();
  r.torso_roll = rp.x() + config_.effects.imu_roll_bias_rad;
  r.torso_pitch = rp.y() + config_.effects.imu_pitch_bias_rad;
  r.gyro = R_WT.transpose() * s.w_WT;
  // Accelerometer: the IMU point's mean acceleration over the last control period (its
  // velocity differenced at the samples), minus gravity, in the torso frame.
  const Eigen::Vector3d v = ImuPointVelocity();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  if (has_last_imu_velocity_) a_W = (v - last_imu_velocity_) / model_.actuation().control_period;
  last_imu_velocity_ = v;
  has_last_imu_velocity_ = true;
  r.accel = R_WT.transpose() * (a_W + Eigen::Vector3d(0, 0, config_.gravity));
  if (noise) {
    const double roll = imu_rng_.Gaussian(0.0, imu.angle_noise_sd);
    const double pitch = imu_rng_.Gaussian(0.0, imu.angle_noise_sd);
    Eigen::Vector3d gyro, accel;
    for (int i = 0; i < 3; ++i) gyro[i] = imu_rng_.Gaussian(0.0, imu.gyro_noise_sd);
    for (int i = 0; i < 3; ++i) accel[i] = imu_rng_.Gaussian(0.0, imu.accel_noise_sd);
    const double m = config_.mirrored_noise ? -1.0 : 1.0;  // roll, yaw rates, lateral force
    r.torso_roll += m * roll;
    r.torso_pitch += pitch;
    r.gyro += Eigen::Vector3d(m * gyro.x(), gyro.y(), m * gyro.z());
    r.accel += Eigen::Vector3d(accel.x(), m * accel.y(), accel.z());
  }
  return r;
}

void SimWorld::UpdateMotorConstraints() {
  btMultiBody& robot = *bt_->robot;
  const double dt = config_.physics_step;
  robot.clearForcesAndTorques();
  if (!external_torso_force_W_.isZero()) robot.addBaseForce(ToBt(external_torso_force_W_));
  const Eigen::VectorXd& targets = EffectiveTargets();
  for (int j = 0; j < model_.num_joints(); ++j) {
    const ServoParams& p = servo_[j];
    const double w = ServoSpeedCommand(p, targets[j], MeasuredJoint(j));
    const double v = robot.getJointVel(j);
    // The speed after this step, by the exact solution of the first-order lag; the
    // constraint (gain 1) reaches it with at most the torque limit.
    bt_->motors[j]->setVelocityTarget(v + (w - v) * (1.0 - std::exp(-dt / p.velocity_time_constant)), 1.0);
  }
}

int SimWorld::HeldContactRows(Eigen::MatrixXd& J, Eigen::MatrixXd& U) {
  Bullet& b = *bt_;
  btMultiBody& robot = *b.robot;
  const int size = 6 + robot.getNumDofs();
  const int m = 3 * static_cast<int>(b.floor_contacts.size());
  J.resize(m, size);
  U.resize(size, m);
  b.jacobian.assign(size, 0.0);
  const btVector3 directions[3] = {btVector3(0, 0, 1), btVector3(1, 0, 0), btVector3(0, 1, 0)};
  for (size_t c = 0; c < b.floor_contacts.size(); ++c) {
    for (int d = 0; d < 3; ++d) {
      const int r = 3 * static_cast<int>(c) + d;
      robot.fillContactJacobianMultiDof(b.floor_contacts[c].link, b.floor_contacts[c].point, directions[d],
                                        b.jacobian.data(), b.aba_r, b.aba_v, b.aba_m);
      for (int i = 0; i < size; ++i) J(r, i) = b.jacobian[i];
      robot.calcAccelerationDeltasMultiDof(b.jacobian.data(), b.response.data(), b.aba_r, b.aba_v);
      for (int i = 0; i < size; ++i) U(i, r) = b.response[i];
    }
  }
  return m;
}

bool SimWorld::ResolveBallImpact(int* bullet_link, Eigen::Vector3d* p_W) {
  Bullet& b = *bt_;
  btMultiBody& robot = *b.robot;
  const BallParams& bp = config_.ball;
  const BallState ball = ball_state();
  const std::vector<Eigen::Isometry3d> X = LinkPosesFromBullet();
  // The deepest overlap of the ball with any robot shape.
  SphereContact best;
  int best_link = -1;
  for (int i = 0; i < model_.num_links(); ++i) {
    for (const robot_model::CollisionShape& shape : model_.links()[i].collisions) {
      if (!shape.TouchesBall()) continue;
      const SphereContact c = SphereShapeContact(shape, X[i] * shape.X_LS, ball.p_WBall, bp.radius);
      if (c.touching && c.depth > best.depth) best = c, best_link = i;
    }
  }
  if (best_link < 0) return false;
  const int link = model_.links()[best_link].parent_joint;  // Bullet link; -1 the torso
  *bullet_link = link;
  *p_W = best.p_W;
  // The robot point's velocity and its inverse effective mass, with the floor contacts held.
  if (config_.actuation != Actuation::kDcMotor) {  // the dc_motor servo's pass is current
    robot.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, b.aba_r, b.aba_v, b.aba_m, false, false, false);
  }
  const int size = 6 + robot.getNumDofs();
  const Eigen::Map<const Eigen::VectorXd> v_full(robot.getVelocityVector(), size);
  Eigen::MatrixXd Jp(3, size), Up(size, 3);
  b.jacobian.assign(size, 0.0);
  for (int d = 0; d < 3; ++d) {
    robot.fillContactJacobianMultiDof(link, ToBt(best.p_W), ToBt(Eigen::Vector3d::Unit(d)), b.jacobian.data(),
                                      b.aba_r, b.aba_v, b.aba_m);
    for (int i = 0; i < size; ++i) Jp(d, i) = b.jacobian[i];
    robot.calcAccelerationDeltasMultiDof(b.jacobian.data(), b.response.data(), b.aba_r, b.aba_v);
    for (int i = 0; i < size; ++i) Up(i, d) = b.response[i];
  }
  Eigen::MatrixXd Jc, Uc;
  const int m = HeldContactRows(Jc, Uc);
  Eigen::MatrixXd Up_held = Up;  // the response to a unit impulse at the point, contacts held
  Eigen::LDLT<Eigen::MatrixXd> held;
  if (m > 0) {
    held = FactorHeld(Jc, Uc);
    Up_held -= Uc * held.solve(Jc * Up);
  }
  if (config_.rotor_inertia_on_joint) {
    // The rotors resist the impulse on their own joints: with W the held response to unit
    // joint forces and dq the joints' part of the response, (M + A) gives
    // dq' = (1 + W_q A)^-1 dq and the whole response Up - W A dq'.
    Eigen::MatrixXd W = joint_force_response_;
    if (m > 0) W -= Uc * held.solve(Jc * W);
    const int n = model_.num_joints();
    const Eigen::MatrixXd K = Eigen::MatrixXd::Identity(n, n) + W.bottomRows(n) * armature_.asDiagonal();
    Up_held -= W * armature_.asDiagonal() * K.partialPivLu().solve(Up_held.bottomRows(n));
  }
  const Eigen::Matrix3d K_robot = Jp * Up_held;
  const Eigen::Vector3d r = best.p_W - ball.p_WBall;
  const double I_ball = bp.inertia_factor * bp.mass * bp.radius * bp.radius;
  const Eigen::Vector3d v_ball_point = ball.v_WBall + ball.w_WBall.cross(r);
  const Eigen::Vector3d v_robot_point = Jp * v_full;
  // Coulomb friction combines by product, as Bullet's contacts do (the link's collider holds
  // the foot or link friction of the sidecar).
  const double mu = bp.friction * b.robot_colliders[best_link]->getFriction();
  const ImpactImpulse impulse =
      SolveImpact(v_ball_point - v_robot_point, best.n_W,
                  BallInverseMass(bp.mass, I_ball, r) + 0.5 * (K_robot + K_robot.transpose()), bp.restitution, mu);
  if (impulse.P_W.isZero()) return true;
  b.ball->setBaseVel(ToBt(Eigen::Vector3d(ball.v_WBall + impulse.P_W / bp.mass)));
  b.ball->setBaseOmega(ToBt(Eigen::Vector3d(ball.w_WBall + r.cross(impulse.P_W) / I_ball)));
  const Eigen::VectorXd dv = -Up_held * impulse.P_W;
  robot.applyDeltaVeeMultiDof(dv.data(), 1.0);
  contacts_.ball_robot_impulse += impulse.P_W.norm();
  contacts_.ball_robot_link = best_link;
  return true;
}

void SimWorld::UpdateServos() {
  if (config_.actuation == Actuation::kMotorConstraint) return UpdateMotorConstraints();
  Bullet& b = *bt_;
  btMultiBody& robot = *b.robot;
  const int n = model_.num_joints();
  const double dt = config_.physics_step;
  // The free acceleration (gravity and velocity terms, no motor torque) by one articulated-body
  // pass with dt = 0 (velocities untouched); the pass also caches the configuration's
  // articulated inertias, from which each unit joint force gives one column of the inverse
  // mass matrix. The world adds gravity again in its own step.
  robot.clearForcesAndTorques();
  const btVector3 g(0, 0, -config_.gravity);
  robot.addBaseForce(g * robot.getBaseMass());
  for (int j = 0; j < n; ++j) robot.addLinkForce(j, g * robot.getLinkMass(j));
  if (!external_torso_force_W_.isZero()) robot.addBaseForce(ToBt(external_torso_force_W_));
  robot.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, b.aba_r, b.aba_v, b.aba_m,
                                                             /*isConstraintPass=*/false, false, false);
  const int dofs = robot.getNumDofs();  // the joints; generalised coordinates are 6 + dofs
  const int size = 6 + dofs;
  Eigen::VectorXd a_free_full(size), qdot(n);
  for (int i = 0; i < size; ++i) a_free_full[i] = b.aba_r[dofs + i];
  for (int j = 0; j < n; ++j) qdot[j] = robot.getJointVel(j);
  for (int j = 0; j < n; ++j) {
    b.unit_force[6 + j] = 1.0;
    robot.calcAccelerationDeltasMultiDof(b.unit_force.data(), b.response.data(), b.aba_r, b.aba_v);
    b.unit_force[6 + j] = 0.0;
    for (int i = 0; i < size; ++i) joint_force_response_(i, j) = b.response[i];
  }
  inverse_mass_ = joint_force_response_.bottomRows(n);
  Eigen::VectorXd a_free = a_free_full.tail(n);
  // The floor contacts of the last step, held (no slip, no separation) during this one: with
  // J their velocity rows (3 per point), u_r = Minv J_r^T and G = J Minv J^T, the contact
  // impulse p = -G^-1 J (v + dt a + dt Minv S tau) turns the joints' response into
  // qddot = a_c + Minv_c tau with Minv_c = Minv_jj - U G^-1 U^T, U the joint rows of the u_r,
  // and a_c = a_free - U G^-1 (J v / dt + J a_free). Without this the servo's implicit speed
  // term would treat a stance leg as free and soften it by a factor of 1 + dt C Minv.
  Eigen::MatrixXd J, U_full;
  const int m = HeldContactRows(J, U_full);
  if (m > 0) {
    const Eigen::Map<const Eigen::VectorXd> v_full(robot.getVelocityVector(), size);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt = FactorHeld(J, U_full);
    const Eigen::MatrixXd U = U_full.bottomRows(n);
    inverse_mass_ -= U * ldlt.solve(U.transpose());
    a_free -= U * ldlt.solve(J * v_full / dt + J * a_free_full);
  }
  const Eigen::VectorXd& targets = EffectiveTargets();
  for (int j = 0; j < n; ++j) {
    const ServoParams& p = servo_[j];
    const double w = ServoSpeedCommand(p, targets[j], MeasuredJoint(j));
    // The speed filter, by the exact solution of its first-order lag over the step.
    speed_filter_[j] += (w - speed_filter_[j]) * -std::expm1(-dt / p.velocity_time_constant);
  }
  // Reflected rotor inertia A on its own joint: the joints obey (M + A) qddot = tau + h, which
  // (held contacts) is qddot = K^-1 (a_c + Minv_c tau) with K = 1 + Minv_c A. The servo law is
  // solved with that response; Bullet, which knows only M, gets tau - A qddot, which gives it
  // the same qddot (M qddot = tau - A qddot + h).
  robot.clearForcesAndTorques();
  if (config_.rotor_inertia_on_joint) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> K(Eigen::MatrixXd::Identity(n, n) + inverse_mass_ * armature_.asDiagonal());
    const Eigen::MatrixXd inverse_mass_rotor = K.solve(inverse_mass_);
    const Eigen::VectorXd a_rotor = K.solve(a_free);
    applied_torque_ = ImplicitServoTorques(servo_, speed_filter_, qdot, a_rotor, inverse_mass_rotor, dt);
    const Eigen::VectorXd friction = SolveJointFriction(qdot, a_rotor, inverse_mass_rotor, &applied_torque_);
    const Eigen::VectorXd tau = applied_torque_ + friction;
    const Eigen::VectorXd qddot = a_rotor + inverse_mass_rotor * tau;
    for (int j = 0; j < n; ++j) robot.addJointTorque(j, tau[j] - armature_[j] * qddot[j]);
  } else {
    applied_torque_ = ImplicitServoTorques(servo_, speed_filter_, qdot, a_free, inverse_mass_, dt);
    if (config_.effects.any_joint()) {
      const Eigen::VectorXd friction = SolveJointFriction(qdot, a_free, inverse_mass_, &applied_torque_);
      for (int j = 0; j < n; ++j) robot.addJointTorque(j, applied_torque_[j] + friction[j]);
    } else {
      for (int j = 0; j < n; ++j) robot.addJointTorque(j, applied_torque_[j]);
    }
  }
  if (!external_torso_force_W_.isZero()) robot.addBaseForce(ToBt(external_torso_force_W_));
}

void SimWorld::ReleaseRobot() {
  if (robot_released_) return;
  Bullet& b = *bt_;
  for (auto& m : b.motors) b.world->removeMultiBodyConstraint(m.get());
  for (auto& c : b.robot_colliders) b.world->removeCollisionObject(c.get());
  b.world->removeMultiBody(b.robot.get());
  b.floor_contacts.clear();
  robot_released_ = true;
}

void SimWorld::StepPhysics() {
  if (!robot_released_) {
    if (impact_.contact_time < 0) {
      const btScalar* v = bt_->robot->getVelocityVector();
      bt_->pre_step_velocity.assign(v, v + 6 + bt_->robot->getNumDofs());
    }
    UpdateServos();
    if (bt_->ball && config_.ball.impulse_impact && config_.ball_robot_contact) {
      impulse_contact_ = ResolveBallImpact(&impulse_link_, &impulse_point_W_);
    }
  }
  if (bt_->ball) {
    bt_->ball->clearForcesAndTorques();
    if (config_.effects.any_ball_force()) bt_->ball->addBaseForce(ToBt(BallEffectForce()));
  }
  bt_->world->stepSimulation(config_.physics_step, 0, config_.physics_step);
  ++step_count_;
  if (robot_released_) return;  // the ball alone (the fast-forward)
  AccumulateContacts();
  if (config_.actuation == Actuation::kMotorConstraint) {
    for (int j = 0; j < model_.num_joints(); ++j) {
      applied_torque_[j] = bt_->motors[j]->getAppliedImpulse(0) / config_.physics_step;
    }
  }
  for (int j = 0; j < model_.num_joints(); ++j) {
    extremes_.max_abs_torque[j] = std::max(extremes_.max_abs_torque[j], std::abs(applied_torque_[j]));
    extremes_.max_abs_velocity[j] =
        std::max(extremes_.max_abs_velocity[j], std::abs(bt_->robot->getJointVel(j)));
  }
}

void SimWorld::StepControlCycle(const Eigen::VectorXd& command) {
  if (command.size() != model_.num_joints()) {
    throw std::invalid_argument("world: command has the wrong number of joints");
  }
  targets_ = delay_line_.Push(model_.EnforceCoupling(command));
  extremes_.max_abs_torque.setZero();
  extremes_.max_abs_velocity.setZero();
  contacts_ = ContactSummary{};
  cop_moment_.setZero();
  for (int i = 0; i < steps_per_cycle_; ++i) StepPhysics();
  if (contacts_.floor_normal_force > 0) contacts_.p_WCop = cop_moment_ / contacts_.floor_normal_force;
  contacts_.floor_normal_force /= steps_per_cycle_;
}

void SimWorld::AccumulateContacts() {
  Bullet& b = *bt_;
  const double dt = config_.physics_step;
  b.floor_contacts.clear();
  bool ball_contact = false;
  int ball_link = -1;
  Eigen::Vector3d p_WBallContact = Eigen::Vector3d::Zero();
  btDispatcher* dispatcher = b.world->getDispatcher();
  for (int m = 0; m < dispatcher->getNumManifolds(); ++m) {
    const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(m);
    const btCollisionObject* a = manifold->getBody0();
    const btCollisionObject* c = manifold->getBody1();
    const bool a_floor = a == b.floor.get(), c_floor = c == b.floor.get();
    const bool a_ball = b.ball_collider && a == b.ball_collider.get();
    const bool c_ball = b.ball_collider && c == b.ball_collider.get();
    const btMultiBodyLinkCollider* robot_part = nullptr;
    for (const btCollisionObject* o : {a, c}) {
      const auto* col = btMultiBodyLinkCollider::upcast(o);
      if (col != nullptr && col->m_multiBody == b.robot.get()) robot_part = col;
    }
    if (robot_part == nullptr) continue;
    for (int i = 0; i < manifold->getNumContacts(); ++i) {
      const btManifoldPoint& pt = manifold->getContactPoint(i);
      const double impulse = pt.getAppliedImpulse();
      if (impulse <= 0) continue;
      if (a_floor || c_floor) {
        const btVector3& p = a_floor ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
        b.floor_contacts.push_back({robot_part->m_link, a_floor ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA()});
        const double f = impulse / dt;
        contacts_.floor_normal_force += f;
        cop_moment_ += f * ToEigen(p);
      } else if (a_ball || c_ball) {
        contacts_.ball_robot_impulse += impulse;
        const int bullet_link = robot_part->m_link;
        if (!ball_contact) {
          ball_contact = true;
          ball_link = bullet_link;
          p_WBallContact = ToEigen(a_ball ? pt.getPositionWorldOnB() : pt.getPositionWorldOnA());
        }
        contacts_.ball_robot_link = bullet_link < 0 ? 0 : model_.joints()[bullet_link].child_link;
      }
    }
  }
  if (config_.ball.impulse_impact) {
    ball_contact = impulse_contact_;
    ball_link = impulse_link_;
    p_WBallContact = impulse_point_W_;
  }
  RecordImpact(ball_contact, ball_link, p_WBallContact);
}

void SimWorld::RecordImpact(bool ball_contact, int bullet_link, const Eigen::Vector3d& p_W) {
  Bullet& b = *bt_;
  if (impact_.contact_time < 0) {
    if (!ball_contact) return;
    impact_.contact_time = time();
    impact_.link = bullet_link < 0 ? 0 : model_.joints()[bullet_link].child_link;
    impact_.p_WContact = p_W;
    const int size = 6 + b.robot->getNumDofs();
    b.jacobian.assign(size, 0.0);
    const btVector3 axes[3] = {btVector3(1, 0, 0), btVector3(0, 1, 0), btVector3(0, 0, 1)};
    for (int d = 0; d < 3; ++d) {
      b.robot->fillContactJacobianMultiDof(bullet_link, ToBt(p_W), axes[d], b.jacobian.data(), b.aba_r, b.aba_v,
                                           b.aba_m);
      double v = 0;
      for (int i = 0; i < size; ++i) v += b.jacobian[i] * b.pre_step_velocity[i];
      impact_.v_WContactPoint[d] = v;
    }
    return;
  }
  // Separation: the first step without ball-robot contact after the first contact, unless
  // contact resumes within kSeparationGap (a step without an impulse inside one impact).
  constexpr double kSeparationGap = 0.002;  // s
  if (impact_.separation_time >= 0 && !impact_.separated) {
    if (ball_contact) {
      impact_.separation_time = -1.0;
    } else if (time() - impact_.separation_time >= kSeparationGap) {
      impact_.separated = true;
    }
    return;
  }
  if (impact_.separation_time < 0 && !ball_contact) {
    impact_.separation_time = time();
    impact_.v_WBallLaunch = ball_state().v_WBall;
    impact_.w_WBallLaunch = ball_state().w_WBall;
  }
}

std::vector<Eigen::Isometry3d> SimWorld::LinkPosesFromBullet() const {
  Bullet& b = *bt_;
  b.robot->forwardKinematics(b.scratch_q, b.scratch_v);
  std::vector<Eigen::Isometry3d> X(model_.num_links());
  X[0] = ToEigen(b.robot->getBaseWorldTransform()) * b.frames[0].X_LB.inverse();
  for (int j = 0; j < model_.num_joints(); ++j) {
    const int link = model_.joints()[j].child_link;
    X[link] = ToEigen(b.robot->getLink(j).m_cachedWorldTransform) * b.frames[link].X_LB.inverse();
  }
  return X;
}

Eigen::Vector3d SimWorld::CenterOfMassFromBullet() const {
  Bullet& b = *bt_;
  b.robot->forwardKinematics(b.scratch_q, b.scratch_v);
  double mass = b.robot->getBaseMass();  // the torso's, with the torso_mass effect
  Eigen::Vector3d sum = mass * ToEigen(b.robot->getBasePos());
  for (int j = 0; j < model_.num_joints(); ++j) {
    sum += b.robot->getLinkMass(j) * ToEigen(b.robot->getLink(j).m_cachedWorldTransform.getOrigin());
    mass += b.robot->getLinkMass(j);
  }
  return sum / mass;
}

const Eigen::VectorXd& SimWorld::EffectiveTargets() {
  const std::vector<JointEffects>& e = config_.effects.joints;
  if (e.empty()) return targets_;
  const double dt = config_.physics_step;
  for (size_t j = 0; j < e.size(); ++j) {
    // command_lag: the exact solution of tau x' = u - x over the step.
    if (e[j].command_lag_s > 0) {
      lagged_target_[j] += (targets_[j] - lagged_target_[j]) * -std::expm1(-dt / e[j].command_lag_s);
    } else {
      lagged_target_[j] = targets_[j];
    }
    // backlash: the play operator, out within half the width of its input.
    const double half = 0.5 * e[j].backlash_rad;
    backlash_target_[j] = std::clamp(backlash_target_[j], lagged_target_[j] - half, lagged_target_[j] + half);
  }
  return backlash_target_;
}

double SimWorld::MeasuredJoint(int j) const {
  const double q = bt_->robot->getJointPos(j);
  return config_.effects.joints.empty() ? q : q + config_.effects.joints[j].encoder_offset_rad;
}

Eigen::VectorXd SimWorld::SolveJointFriction(const Eigen::VectorXd& qdot, const Eigen::VectorXd& a,
                                             const Eigen::MatrixXd& Minv, Eigen::VectorXd* motor) const {
  const std::vector<JointEffects>& e = config_.effects.joints;
  Eigen::VectorXd friction = Eigen::VectorXd::Zero(qdot.size());
  if (e.empty()) return friction;
  const double dt = config_.physics_step;
  const Eigen::VectorXd qddot = a + Minv * *motor;
  for (size_t j = 0; j < e.size(); ++j) {
    const double b = e[j].viscous_friction_N_m_s, fc = e[j].coulomb_friction_N_m;
    if (b <= 0 && fc <= 0) continue;
    // The joint's own law, the other joints' torques held: its speed at the end of the step is
    // v1 = v0 + dt d (tau_m + tau_f), d its own inverse inertia, v0 without its own torque.
    const ServoParams& p = servo_[j];
    const double d = Minv(j, j), C = p.SpeedGain(), w = speed_filter_[j];
    const double v0 = qdot[j] + dt * (qddot[j] - d * (*motor)[j]);
    const auto [lo, hi] = MotorTorqueBounds(p, qdot[j]);
    // Sticks (v1 = 0) when the Coulomb torque can hold what the motor and the rest apply.
    const double motor_still = std::clamp(C * w, lo, hi);
    const double hold = -v0 / (dt * d) - motor_still;
    if (std::abs(hold) <= fc) {
      (*motor)[j] = motor_still;
      friction[j] = hold;
      continue;
    }
    // Slides: Coulomb at its limit against the motion, viscous -b v1, the motor's C (w - v1)
    // within its bounds.
    const double coulomb = hold > 0 ? fc : -fc;
    double v1 = (v0 + dt * d * (C * w + coulomb)) / (1.0 + dt * d * (C + b));
    double tau_m = C * (w - v1);
    if (tau_m < lo || tau_m > hi) {
      tau_m = std::clamp(tau_m, lo, hi);
      v1 = (v0 + dt * d * (tau_m + coulomb)) / (1.0 + dt * d * b);
    }
    (*motor)[j] = tau_m;
    friction[j] = coulomb - b * v1;
  }
  return friction;
}

Eigen::Vector3d SimWorld::BallEffectForce() const {
  const PlantEffects& e = config_.effects;
  const BallParams& p = config_.ball;
  const BallState s = ball_state();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  const Eigen::Vector3d v_h(s.v_WBall.x(), s.v_WBall.y(), 0.0);
  const bool on_floor = s.p_WBall.z() < p.radius + 1e-3;
  // rolling_drag: a force at the centre F gives a rolling ball a = F / (m (1 + k)).
  if (on_floor) f -= p.mass * (1.0 + p.inertia_factor) * e.rolling_drag_1_s * v_h;
  f -= 0.5 * kAirDensity * e.air_drag_coefficient * M_PI * p.radius * p.radius * s.v_WBall.norm() * s.v_WBall;
  f += p.mass * config_.gravity * std::sin(e.field_slope_rad) *
       Eigen::Vector3d(std::cos(e.field_slope_direction_rad), std::sin(e.field_slope_direction_rad), 0.0);
  return f;
}

double SimWorld::TorsoTilt() const {
  const Eigen::Vector3d z = robot_state().X_WT.linear().col(2);
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

bool SimWorld::Fallen() const {
  return TorsoTilt() > M_PI / 4 || robot_state().X_WT.translation().z() < 0.15;
}

}  // namespace kickbench::harness
