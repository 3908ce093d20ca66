// Internal layout of a World: the Bullet objects and the bookkeeping shared by world.cpp (building, stepping,
// queries), world_state.cpp (snapshot/restore) and start_sampler.cpp.
#pragma once

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <memory>
#include <vector>

#include "model/kinematics.h"
#include "model/shape_geometry.h"
#include "physics/bullet_eigen.h"
#include "physics/collision_shapes.h"
#include "physics/solver_counters.h"
#include "physics/world.h"

namespace scp {

class Stepper;

// Bullet's joint motor with its commands readable: the generalized solver forms its rows from them.
class DriveMotor : public btMultiBodyJointMotor {
public:
    using btMultiBodyJointMotor::btMultiBodyJointMotor;
    double desired_velocity() const { return m_desiredVelocity; }
    double desired_position() const { return m_desiredPosition; }
    double velocity_gain() const { return m_kd; }
    double position_gain() const { return m_kp; }
};

// Robot link pairs named by the model never reach the narrow phase; everything else follows group/mask.
class PairFilter : public btOverlapFilterCallback {
public:
    PairFilter(int robot_bodies, const std::vector<std::pair<int, int>>& excluded);
    void exclude(int body_a, int body_b);
    bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override;

private:
    int robot_bodies_;
    std::vector<unsigned char> excluded_;  // (robot_bodies + 1)^2, indexed by body id
};

struct World::Impl {
    std::shared_ptr<const Model> model;

    std::unique_ptr<btDefaultCollisionConfiguration> configuration;
    std::unique_ptr<btCollisionDispatcher> dispatcher;
    std::unique_ptr<btDbvtBroadphase> broadphase;
    std::unique_ptr<btMultiBodyConstraintSolver> solver;  // SequentialImpulseSolver or CountingDirectSolver
    std::unique_ptr<CountingDynamicsWorld> dynamics;
    // One physics step of the model's solver (physics/stepper.h), chosen at creation; made last, as the
    // generalized solver's reads the robot and the objects.
    std::unique_ptr<Stepper> stepper;
    PhysicsCounters counters;  // not part of the state
    std::unique_ptr<PairFilter> filter;

    CollisionShapes shapes;  // every collision shape of this world

    // Links attached by fixed joints ride on the nearest ancestor with a moving joint (their carrier), so the
    // multibody has one link per moving joint: Featherstone's cost grows with links, fixed ones included.
    std::unique_ptr<btMultiBody> multibody;
    // The model's carried links (model/carried_links.h), under the names the multibody code uses.
    const std::vector<int>& carrier;
    const std::vector<Eigen::Isometry3d>& frame_in_carrier;
    const std::vector<Eigen::Isometry3d>& carrier_inertial;
    const std::vector<double>& combined_mass;
    const std::vector<Eigen::Vector3d>& combined_inertia;
    std::vector<int> link_to_multibody;     // robot link -> multibody link of its carrier, -1 for the root
    std::vector<std::pair<btMultiBodyLinkCollider*, btMultiBodyLinkCollider*>> riders;  // (rider, carrier's slot)
    std::vector<std::unique_ptr<btMultiBodyLinkCollider>> link_colliders;  // per robot link, may be null
    std::vector<std::unique_ptr<DriveMotor>> motors;                       // per robot joint, null if fixed
    std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;   // per robot joint, may be null
    std::vector<double> motor_targets;      // per robot joint: the velocity target now set (state)
    // per robot joint: the commanded position (state). Velocity actions: the velocity target integrated over
    // time, within a bounded lag of q; position actions: the sum of the commanded displacements.
    std::vector<double> tracked_positions;
    // per robot joint with an acceleration limit: the velocity its drive is running at (state)
    std::vector<double> drive_velocities;
    double resting_base_height = 0.0;  // root link z that puts the robot's lowest point on the floor

    std::vector<std::unique_ptr<btCollisionObject>> statics;  // per scene element, null if movable
    // Elements on a slide or swing schedule: kinematic bodies (also in statics) posed from the time alone, so
    // that a state's time fixes them exactly and contacts never move them.
    struct Kinematic {
        int element;
        btRigidBody* body;
    };
    std::vector<Kinematic> kinematics;
    std::vector<std::unique_ptr<btRigidBody>> objects;         // per movable object
    std::vector<btTransform> object_com_offsets;              // element frame -> body (COM) frame

    // Every collision object in the order it is (re-)added to the world: fixes pair and manifold order.
    struct Registration {
        btCollisionObject* object;
        btRigidBody* rigid;  // non-null for dynamic objects
        int group;
        int mask;
    };
    std::vector<Registration> registrations;

    double time = 0.0;
    // Contact log (not part of the state): robot-involved pairs since the last clear, and saturated drives.
    std::vector<ContactRecord> contact_records;  // unsorted; looked up linearly (a handful of pairs)
    int logged_steps = 0;
    std::vector<uint64_t> saturated;  // per robot joint: physics steps in which its drive gave its full effort
    btAlignedObjectArray<btQuaternion> scratch_rotations;
    btAlignedObjectArray<btVector3> scratch_origins;

    explicit Impl(std::shared_ptr<const Model> model_in);
    ~Impl();

    void build_robot();
    void move_riders();
    void build_scene();

    // Puts the robot at a configuration: root link frame in the world, one position per robot joint
    // (fixed joints ignored), zero velocities and motor targets.
    void set_robot_configuration(const Eigen::Isometry3d& root_frame, const std::vector<double>& joint_positions);
    void place_objects_as_in_scene();
    void refresh_robot_kinematics();
    // Drops every contact cache and re-adds objects in registration order (see world_state.cpp).
    void canonicalize_caches();
    void step_physics(int steps);
    // Poses the kinematic elements at time `next`, coming from time `now`: Bullet gives each the velocity of
    // that motion over the coming step (saveKinematicState), which is what its contacts push with.
    void pose_kinematics(double now, double next);
    // Adds this step's robot contacts and saturated drives to the log.
    void log_contacts();
    void clear_log();
    void set_motor_target(int joint, double velocity);
    // Hands each motor its command for the next physics step from its drive's law (model/drive_laws.h) and
    // advances the drives' state by one step.
    void advance_motor_tracking();
    // Every drive that may lag behind its commanded position (acceleration-limited ones; all of them under
    // position actions) at that position and at rest.
    bool drives_settled() const;
    bool position_actions() const { return model->options.action_interface == SCP_ACTIONS_POSITION; }

    Eigen::Isometry3d link_frame(int link) const;
    Eigen::AlignedBox3d link_collision_bounds(int link) const;  // world bounds of a link's collision shapes
    btTransform link_com(int link) const;
};

}  // namespace scp
