// Building a Bullet world from a Model, stepping it with actions, and reading it back.
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "common/error.h"
#include "model/drive_laws.h"
#include "model/schedule.h"
#include "model/shape_geometry.h"
#include "physics/stepper.h"
#include "physics/world_impl.h"

namespace scp {

namespace {

// Objects fall asleep only when nearly still, so slow sliding or rolling is simulated to the end.
constexpr double kSleepLinear = 0.02;
constexpr double kSleepAngular = 0.05;
// A settling drive has arrived when it has stopped (rad/s or m/s) this close to its commanded position (rad or
// m). With its truncated iterations the solver cannot quite deliver the last, small catch-up velocities of a
// long chain, so a held arm comes to rest a little short of where it was sent (measured up to 1.3e-3 at 50
// cold iterations, 3e-4 at 100); it rests at the same place in both branches of an experiment, so stopping
// there keeps them alike.
constexpr double kSettledPosition = 5e-3;
constexpr double kSettledVelocity = 1e-3;
// A drive that applied this fraction of its effort limit in a step gave all it has.
constexpr double kSaturatedEffort = 0.999;

}  // namespace


Eigen::AlignedBox3d World::Impl::link_collision_bounds(int link) const {
    return scp::link_collision_bounds(model->robot.links[link], link_frame(link));
}

PairFilter::PairFilter(int robot_bodies, const std::vector<std::pair<int, int>>& excluded)
    : robot_bodies_(robot_bodies), excluded_((robot_bodies + 1) * (robot_bodies + 1), 0) {
    for (const auto& [a, b] : excluded) exclude(a, b);
}

void PairFilter::exclude(int body_a, int body_b) {
    excluded_[body_a * (robot_bodies_ + 1) + body_b] = 1;
    excluded_[body_b * (robot_bodies_ + 1) + body_a] = 1;
}

bool PairFilter::needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const {
    if (!(a->m_collisionFilterGroup & b->m_collisionFilterMask) || !(b->m_collisionFilterGroup & a->m_collisionFilterMask))
        return false;
    const int id_a = static_cast<const btCollisionObject*>(a->m_clientObject)->getUserIndex();
    const int id_b = static_cast<const btCollisionObject*>(b->m_clientObject)->getUserIndex();
    if (id_a >= 1 && id_b >= 1 && id_a <= robot_bodies_ && id_b <= robot_bodies_)
        return !excluded_[id_a * (robot_bodies_ + 1) + id_b];
    return true;
}

World::Impl::Impl(std::shared_ptr<const Model> model_in)
    : model(std::move(model_in)),
      carrier(model->carried.carrier),
      frame_in_carrier(model->carried.frame_in_carrier),
      carrier_inertial(model->carried.carrier_inertial),
      combined_mass(model->carried.combined_mass),
      combined_inertia(model->carried.combined_inertia) {
    configuration = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(configuration.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = make_constraint_solver(model->options, counters);
    dynamics = std::make_unique<CountingDynamicsWorld>(dispatcher.get(), broadphase.get(), solver.get(),
                                                       configuration.get());
    dynamics->counters = &counters;
    const ModelOptions& options = model->options;
    dynamics->setGravity(btVector3(0, 0, -options.gravity));
    configure_constraint_solver(dynamics->getSolverInfo(), options);
    filter = std::make_unique<PairFilter>(static_cast<int>(model->robot.links.size()), model->excluded_link_pairs);
    dynamics->getPairCache()->setOverlapFilterCallback(filter.get());

    build_robot();
    build_scene();
    set_robot_configuration(model->robot.fixed_base ? model->robot.fixed_base_origin : Eigen::Isometry3d::Identity(),
                            zero_joint_positions(model->robot));
    canonicalize_caches();
    stepper = make_stepper(*this);
}

World::Impl::~Impl() {
    for (auto& constraint : motors)
        if (constraint) dynamics->removeMultiBodyConstraint(constraint.get());
    for (auto& constraint : limits)
        if (constraint) dynamics->removeMultiBodyConstraint(constraint.get());
    for (auto it = registrations.rbegin(); it != registrations.rend(); ++it) {
        if (!it->object->getBroadphaseHandle()) continue;
        if (it->rigid) dynamics->removeRigidBody(it->rigid);
        else dynamics->removeCollisionObject(it->object);
    }
    if (multibody) dynamics->removeMultiBody(multibody.get());
}

void World::Impl::build_robot() {
    const RobotDesc& robot = model->robot;
    // Links on one carrier form one rigid body: contacts between them would only cost solver work.
    for (size_t a = 0; a < robot.links.size(); ++a)
        for (size_t b = a + 1; b < robot.links.size(); ++b)
            if (carrier[a] == carrier[b])
                filter->exclude(model->robot_body_id(static_cast<int>(a)), model->robot_body_id(static_cast<int>(b)));
    std::vector<int> moving;  // carriers other than the root, parents first
    for (size_t k = 1; k < robot.topological_links.size(); ++k)
        if (carrier[robot.topological_links[k]] == robot.topological_links[k]) moving.push_back(robot.topological_links[k]);
    std::vector<int> carrier_index(robot.links.size(), -1);
    for (size_t k = 0; k < moving.size(); ++k) carrier_index[moving[k]] = static_cast<int>(k);
    link_to_multibody.assign(robot.links.size(), -1);
    for (size_t l = 0; l < robot.links.size(); ++l) link_to_multibody[l] = carrier_index[carrier[l]];

    const int root = robot.root_link;
    multibody = std::make_unique<btMultiBody>(static_cast<int>(moving.size()), combined_mass[root],
                                              to_bt(combined_inertia[root]), robot.fixed_base, false);
    for (int link : moving) {
        const RobotJoint& joint = robot.joints[robot.links[link].parent_joint];
        const int parent = carrier[joint.parent_link];
        // Multibody links live in their centre-of-mass frames: express the joint in the parent's and child's.
        const Eigen::Isometry3d joint_in_parent_com =
            carrier_inertial[parent].inverse() * frame_in_carrier[joint.parent_link] * joint.origin;
        const Eigen::Isometry3d link_in_child_com = carrier_inertial[link].inverse();
        const Eigen::Quaterniond rotation_parent_to_this(link_in_child_com.linear() *
                                                         joint_in_parent_com.linear().transpose());
        const btQuaternion rotation(rotation_parent_to_this.x(), rotation_parent_to_this.y(),
                                    rotation_parent_to_this.z(), rotation_parent_to_this.w());
        const btVector3 axis = to_bt(Eigen::Vector3d(link_in_child_com.linear() * joint.axis));
        const btVector3 parent_com_to_pivot = to_bt(Eigen::Vector3d(joint_in_parent_com.translation()));
        const btVector3 pivot_to_com = -to_bt(Eigen::Vector3d(link_in_child_com.translation()));
        const int mb = link_to_multibody[link];
        const int mb_parent = link_to_multibody[parent];
        const btVector3 inertia = to_bt(combined_inertia[link]);
        if (joint.type == JointType::Prismatic) {
            multibody->setupPrismatic(mb, combined_mass[link], inertia, mb_parent, rotation, axis, parent_com_to_pivot,
                                      pivot_to_com, true);
        } else {
            multibody->setupRevolute(mb, combined_mass[link], inertia, mb_parent, rotation, axis, parent_com_to_pivot,
                                     pivot_to_com, true);
        }
    }
    multibody->finalizeMultiDof();
    multibody->setHasSelfCollision(model->options.self_collision);
    multibody->setCanSleep(false);
    dynamics->addMultiBody(multibody.get());

    // One collider per URDF link (its own friction and body id), on its carrier's multibody link. Bullet moves
    // one collider per multibody link; the others (riders) copy its transform after every step.
    link_colliders.resize(robot.links.size());
    for (int link_index : robot.topological_links) {
        const RobotLink& link = robot.links[link_index];
        if (link.collisions.empty()) continue;
        const int mb = link_to_multibody[link_index];
        const int holder = carrier[link_index];
        auto collider = std::make_unique<btMultiBodyLinkCollider>(multibody.get(), mb);
        collider->setCollisionShape(
            shapes.compound(link.collisions, carrier_inertial[holder].inverse() * frame_in_carrier[link_index]));
        collider->setFriction(link.friction);
        collider->setRollingFriction(link.rolling_friction);
        collider->setSpinningFriction(link.spinning_friction);
        if (link.contact_stiffness > 0.0) collider->setContactStiffnessAndDamping(link.contact_stiffness, link.contact_damping);
        if (link.friction_anchor)
            collider->setCollisionFlags(collider->getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
        collider->setUserIndex(model->robot_body_id(link_index));
        const bool welded = robot.fixed_base && mb == -1;
        const int group = welded ? btBroadphaseProxy::StaticFilter : btBroadphaseProxy::DefaultFilter;
        const int mask = welded ? btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter
                                : btBroadphaseProxy::AllFilter;
        btMultiBodyLinkCollider* slot = mb == -1 ? multibody->getBaseCollider() : multibody->getLink(mb).m_collider;
        if (!slot) {
            if (mb == -1) multibody->setBaseCollider(collider.get());
            else multibody->getLink(mb).m_collider = collider.get();
        } else {
            riders.emplace_back(collider.get(), slot);
        }
        registrations.push_back({collider.get(), nullptr, group, mask});
        link_colliders[link_index] = std::move(collider);
    }

    const double dt = model->options.physics_dt;
    motors.resize(robot.joints.size());
    limits.resize(robot.joints.size());
    motor_targets.assign(robot.joints.size(), 0.0);
    tracked_positions.assign(robot.joints.size(), 0.0);
    drive_velocities.assign(robot.joints.size(), 0.0);
    saturated.assign(robot.joints.size(), 0);
    for (size_t j = 0; j < robot.joints.size(); ++j) {
        const RobotJoint& joint = robot.joints[j];
        if (joint.type == JointType::Fixed) continue;
        const int mb = link_to_multibody[joint.child_link];
        const double max_impulse = joint.max_effort * model->options.motor_effort_scale * dt;
        // Finalized now rather than at the first step, so their impulse memory exists and can be cleared.
        motors[j] = std::make_unique<DriveMotor>(multibody.get(), mb, 0.0, max_impulse);
        motors[j]->finalizeMultiDof();
        dynamics->addMultiBodyConstraint(motors[j].get());
        if (joint.has_limits) {
            limits[j] = std::make_unique<btMultiBodyJointLimitConstraint>(multibody.get(), mb, joint.lower, joint.upper);
            limits[j]->finalizeMultiDof();
            dynamics->addMultiBodyConstraint(limits[j].get());
        }
    }
}

void World::Impl::build_scene() {
    const SceneDesc& scene = model->scene;
    statics.resize(scene.elements.size());
    for (size_t e = 0; e < scene.elements.size(); ++e) {
        const SceneElement& element = scene.elements[e];
        const int body_id = model->element_body_id(static_cast<int>(e));
        if (element.movable()) {
            // Uniform density over the parts; the body frame sits at the centre of mass on the principal axes.
            std::vector<double> masses;
            double total_volume = 0.0;
            for (const Shape& part : element.parts) total_volume += part_volume(part);
            for (const Shape& part : element.parts) masses.push_back(element.mass * part_volume(part) / total_volume);
            btCompoundShape* compound = shapes.compound(element.parts, Eigen::Isometry3d::Identity());
            btTransform principal;
            btVector3 inertia;
            compound->calculatePrincipalAxisTransform(masses.data(), principal, inertia);
            const btTransform to_com = principal.inverse();
            for (int c = 0; c < compound->getNumChildShapes(); ++c)
                compound->updateChildTransform(c, to_com * compound->getChildTransform(c), false);
            compound->recalculateLocalAabb();
            btRigidBody::btRigidBodyConstructionInfo info(element.mass, nullptr, compound, inertia);
            info.m_friction = element.friction;
            info.m_linearSleepingThreshold = kSleepLinear;
            info.m_angularSleepingThreshold = kSleepAngular;
            auto body = std::make_unique<btRigidBody>(info);
            body->setUserIndex(body_id);
            registrations.push_back({body.get(), body.get(), btBroadphaseProxy::DefaultFilter,
                                     btBroadphaseProxy::AllFilter});
            objects.push_back(std::move(body));
            object_com_offsets.push_back(principal);
        } else if (element.schedule.moves()) {
            btCollisionShape* shape = shapes.compound(element.parts, Eigen::Isometry3d::Identity());
            btRigidBody::btRigidBodyConstructionInfo info(0.0, nullptr, shape);
            info.m_friction = element.friction;
            auto body = std::make_unique<btRigidBody>(info);
            // Massless bodies come out static; kinematic ones must stay awake so that Bullet reads their motion
            // every step and wakes what they touch.
            body->setCollisionFlags((body->getCollisionFlags() & ~btCollisionObject::CF_STATIC_OBJECT) |
                                    btCollisionObject::CF_KINEMATIC_OBJECT);
            body->setActivationState(DISABLE_DEACTIVATION);
            body->setUserIndex(body_id);
            // Like the static elements, they skip pairs with the static elements: neither can move the other.
            registrations.push_back({body.get(), body.get(), btBroadphaseProxy::KinematicFilter,
                                     btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter ^
                                         btBroadphaseProxy::KinematicFilter});
            kinematics.push_back({static_cast<int>(e), body.get()});
            statics[e] = std::move(body);
        } else {
            auto object = std::make_unique<btCollisionObject>();
            object->setCollisionShape(shapes.compound(element.parts, Eigen::Isometry3d::Identity()));
            object->setWorldTransform(to_bt(element.pose));
            object->setFriction(element.friction);
            object->setCollisionFlags(object->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
            // As Bullet does for static rigid bodies: a static object counts as asleep, so pairs of it and a
            // sleeping object skip the narrow phase (38 of the 44 manifolds per step in the apartment were
            // resting objects against furniture and floor).
            object->setActivationState(ISLAND_SLEEPING);
            object->setUserIndex(body_id);
            registrations.push_back({object.get(), nullptr, btBroadphaseProxy::StaticFilter,
                                     btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter});
            statics[e] = std::move(object);
        }
    }
    place_objects_as_in_scene();

    // Resting height: the robot's lowest collision point at the zero pose touches the top of the floor, with
    // the link frames as this world's multibody computes them.
    if (!model->robot.fixed_base) {
        set_robot_configuration(Eigen::Isometry3d::Identity(), zero_joint_positions(model->robot));
        std::vector<Eigen::Isometry3d> frames(model->robot.links.size());
        for (size_t link = 0; link < frames.size(); ++link) frames[link] = link_frame(static_cast<int>(link));
        resting_base_height = scp::resting_base_height(*model, frames);
    }
}

void World::Impl::place_objects_as_in_scene() {
    for (size_t i = 0; i < objects.size(); ++i) {
        const SceneElement& element = model->scene.elements[model->object_elements[i]];
        btRigidBody& body = *objects[i];
        body.setCenterOfMassTransform(to_bt(element.pose) * object_com_offsets[i]);
        body.setInterpolationWorldTransform(body.getWorldTransform());
        body.setLinearVelocity(btVector3(0, 0, 0));
        body.setAngularVelocity(btVector3(0, 0, 0));
        body.setInterpolationLinearVelocity(btVector3(0, 0, 0));
        body.setInterpolationAngularVelocity(btVector3(0, 0, 0));
        body.clearForces();
        body.forceActivationState(ACTIVE_TAG);
        body.setDeactivationTime(0);
    }
}

void World::Impl::set_robot_configuration(const Eigen::Isometry3d& root_frame,
                                          const std::vector<double>& joint_positions) {
    const RobotDesc& robot = model->robot;
    multibody->setBaseWorldTransform(to_bt(root_frame * carrier_inertial[robot.root_link]));
    multibody->setBaseVel(btVector3(0, 0, 0));
    multibody->setBaseOmega(btVector3(0, 0, 0));
    for (size_t j = 0; j < robot.joints.size(); ++j) {
        if (robot.joints[j].type == JointType::Fixed) continue;
        const int mb = link_to_multibody[robot.joints[j].child_link];
        multibody->setJointPos(mb, joint_positions[j]);
        multibody->setJointVel(mb, 0.0);
        set_motor_target(static_cast<int>(j), 0.0);
        tracked_positions[j] = joint_positions[j];
        drive_velocities[j] = 0.0;
    }
    refresh_robot_kinematics();
}

void World::Impl::set_motor_target(int joint, double velocity) { motor_targets[joint] = velocity; }

void World::Impl::refresh_robot_kinematics() {
    multibody->clearForcesAndTorques();
    multibody->clearConstraintForces();
    multibody->forwardKinematics(scratch_rotations, scratch_origins);
    multibody->updateCollisionObjectWorldTransforms(scratch_rotations, scratch_origins);
    move_riders();
}

void World::Impl::move_riders() {
    for (const auto& [rider, slot] : riders) {
        rider->setWorldTransform(slot->getWorldTransform());
        rider->setInterpolationWorldTransform(slot->getInterpolationWorldTransform());
    }
}

void World::Impl::advance_motor_tracking() {
    const RobotDesc& robot = model->robot;
    const DriveSetup& drives = model->drives;
    const double dt = model->options.physics_dt;
    if (drives.base.present()) base_twist_law(drives.base, dt, motor_targets, drive_velocities);
    for (size_t j = 0; j < robot.joints.size(); ++j) {
        if (!motors[j]) continue;
        const RobotJoint& joint = robot.joints[j];
        const double q = multibody->getJointPos(link_to_multibody[joint.child_link]);
        DriveState drive{tracked_positions[j], drive_velocities[j]};
        MotorCommand command;
        if (drives.velocity_only() && !position_actions()) {
            command = velocity_only_law(q, motor_targets[j]);
        } else if (drives.modes[j] == DriveMode::Trajectory) {
            command = trajectory_law(joint, motor_targets[j], q, dt, drive);
        } else if (position_actions()) {
            command = position_servo_law(joint, q, dt, drive);
        } else {
            // A wheel of a slew-limited base follows the base's filtered twist, not its raw target.
            const int index = static_cast<int>(j);
            const bool base_wheel = index == drives.base.left_joint || index == drives.base.right_joint;
            command = velocity_tracking_law(joint, base_wheel ? drive_velocities[j] : motor_targets[j], q, dt, drive);
        }
        tracked_positions[j] = drive.tracked_position;
        drive_velocities[j] = drive.velocity;
        motors[j]->setPositionTarget(command.position_target, command.position_gain);
        motors[j]->setVelocityTarget(command.velocity_target, 1.0);
    }
}

bool World::Impl::drives_settled() const {
    const RobotDesc& robot = model->robot;
    // Under the real profile a drive has also settled only when its reference has stopped: a ramped base still
    // rolls, and a trajectory still runs, after its command went to zero.
    if (model->drives.profile == SCP_DRIVES_REAL)
        for (size_t j = 0; j < robot.joints.size(); ++j)
            if (motors[j] && std::fabs(drive_velocities[j]) > kSettledVelocity) return false;
    for (size_t j = 0; j < robot.joints.size(); ++j) {
        if (!motors[j] || (robot.joints[j].max_acceleration <= 0.0 && !position_actions())) continue;
        const int mb = link_to_multibody[robot.joints[j].child_link];
        if (std::fabs(tracked_positions[j] - multibody->getJointPos(mb)) > kSettledPosition ||
            std::fabs(multibody->getJointVel(mb)) > kSettledVelocity)
            return false;
    }
    return true;
}

void World::Impl::pose_kinematics(double now, double next) {
    for (const Kinematic& kinematic : kinematics) {
        const SceneElement& element = model->scene.elements[kinematic.element];
        kinematic.body->setInterpolationWorldTransform(to_bt(scheduled_pose(element, now)));
        kinematic.body->setWorldTransform(to_bt(scheduled_pose(element, next)));
        kinematic.body->setLinearVelocity(btVector3(0, 0, 0));
        kinematic.body->setAngularVelocity(btVector3(0, 0, 0));
    }
}

void World::Impl::step_physics(int steps) {
    const double dt = model->options.physics_dt;
    for (int s = 0; s < steps; ++s) {
        const auto started = std::chrono::steady_clock::now();
        if (!kinematics.empty()) pose_kinematics(time, time + dt);
        advance_motor_tracking();
        stepper->step(dt);
        move_riders();
        log_contacts();
        time += dt;
        ++counters.steps;
        counters.step_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    }
}

void World::Impl::log_contacts() {
    const int robot_bodies = static_cast<int>(model->robot.links.size());
    btDispatcher* manifolds = dynamics->getDispatcher();
    for (int i = 0; i < manifolds->getNumManifolds(); ++i) {
        const btPersistentManifold* manifold = manifolds->getManifoldByIndexInternal(i);
        int a = manifold->getBody0()->getUserIndex();
        int b = manifold->getBody1()->getUserIndex();
        if (a > b) std::swap(a, b);
        if (a < 1 || a > robot_bodies) continue;  // no robot link in this pair
        double impulse = 0.0;
        bool touching = false;
        for (int p = 0; p < manifold->getNumContacts(); ++p) {
            const btManifoldPoint& point = manifold->getContactPoint(p);
            impulse += point.getAppliedImpulse();
            touching = touching || point.getAppliedImpulse() > 0.0 || point.getDistance() < 0.0;
        }
        if (!touching) continue;
        auto record = std::find_if(contact_records.begin(), contact_records.end(),
                                   [&](const ContactRecord& r) { return r.body_a == a && r.body_b == b; });
        if (record == contact_records.end()) {
            contact_records.push_back({a, b, logged_steps, model->is_support_contact(a, b), impulse});
        } else {
            record->max_impulse = std::max(record->max_impulse, impulse);
        }
    }
    for (size_t j = 0; j < motors.size(); ++j) {
        if (!motors[j]) continue;
        const double limit = motors[j]->getMaxAppliedImpulse();
        if (limit > 0.0 && std::fabs(motors[j]->getAppliedImpulse(0)) >= kSaturatedEffort * limit) ++saturated[j];
    }
    ++logged_steps;
}

void World::Impl::clear_log() {
    contact_records.clear();
    logged_steps = 0;
    saturated.assign(model->robot.joints.size(), 0);
}

btTransform World::Impl::link_com(int link) const {
    const int mb = link_to_multibody[link];
    if (mb < 0) return multibody->getBaseWorldTransform();
    const btVector3 origin = multibody->localPosToWorld(mb, btVector3(0, 0, 0));
    const btMatrix3x3 basis = multibody->localFrameToWorld(mb, btMatrix3x3::getIdentity());
    return btTransform(basis, origin);
}

Eigen::Isometry3d World::Impl::link_frame(int link) const {
    return to_eigen(link_com(link)) * carrier_inertial[carrier[link]].inverse() * frame_in_carrier[link];
}

// ------------------------------------------------------------------------------------------------ World

World::World(std::shared_ptr<const Model> model) : impl_(std::make_unique<Impl>(std::move(model))) { reset(); }
World::~World() = default;

const Model& World::model() const { return *impl_->model; }
const std::shared_ptr<const Model>& World::model_ptr() const { return impl_->model; }
double World::time() const { return impl_->time; }

PhysicsCounters World::physics_counters() const { return impl_->counters; }

void World::reset_physics_counters() { impl_->counters = PhysicsCounters(); }

void World::reset() {
    Eigen::Isometry3d root = model().robot.fixed_base ? model().robot.fixed_base_origin : Eigen::Isometry3d::Identity();
    if (!model().robot.fixed_base) root.translation().z() = impl_->resting_base_height;
    impl_->set_robot_configuration(root, zero_joint_positions(model().robot));
    impl_->place_objects_as_in_scene();
    impl_->time = 0.0;
    impl_->canonicalize_caches();
    impl_->clear_log();
}

void World::step(const double* actions, size_t count) {
    const Model& m = model();
    if (count != m.dof_joints.size())
        fail(SCP_ERR_INVALID_ARGUMENT, "actions: expected " + std::to_string(m.dof_joints.size()) +
                                           " values (one per DOF), got " + std::to_string(count));
    if (!actions) fail(SCP_ERR_INVALID_ARGUMENT, "actions: NULL pointer");
    for (size_t d = 0; d < count; ++d) {
        const double a = actions[d];
        const std::string& name = m.robot.joints[m.dof_joints[d]].name;
        if (!std::isfinite(a))
            fail(SCP_ERR_INVALID_ARGUMENT, "actions[" + std::to_string(d) + "] (" + name + ") is not finite");
        if (a < -1.0 || a > 1.0)
            fail(SCP_ERR_INVALID_ARGUMENT, "actions[" + std::to_string(d) + "] (" + name + ") = " +
                                               std::to_string(a) + " is outside [-1, 1]");
    }
    const double duration = m.options.steps_per_action * m.options.physics_dt;
    for (size_t d = 0; d < count; ++d) {
        const int joint = m.dof_joints[d];
        const RobotJoint& description = m.robot.joints[joint];
        if (impl_->position_actions()) {
            // The displacement a velocity action would ask for, commanded at once as a position.
            double& commanded = impl_->tracked_positions[joint];
            commanded += actions[d] * description.max_velocity * duration;
            if (description.has_limits) commanded = std::clamp(commanded, description.lower, description.upper);
        } else {
            impl_->set_motor_target(joint, actions[d] * description.max_velocity);
        }
    }
    impl_->step_physics(m.options.steps_per_action);
}

int World::settle(int max_steps) {
    if (max_steps < 0)
        fail(SCP_ERR_INVALID_ARGUMENT, "settle: max_steps must be >= 0, got " + std::to_string(max_steps));
    for (size_t j = 0; j < impl_->motor_targets.size(); ++j) impl_->set_motor_target(static_cast<int>(j), 0.0);
    // With scheduled elements, every branch of an SC-experiment must end at the same time, or the schedules
    // would show different phases in the two end views: no early stop then.
    const bool run_all = model().has_schedules();
    int steps = 0;
    while (steps < max_steps && (run_all || !impl_->drives_settled())) {
        impl_->step_physics(1);
        ++steps;
    }
    return steps;
}

std::vector<ContactRecord> World::contact_log() const {
    std::vector<ContactRecord> records = impl_->contact_records;
    std::sort(records.begin(), records.end(), [](const ContactRecord& x, const ContactRecord& y) {
        return x.body_a != y.body_a ? x.body_a < y.body_a : x.body_b < y.body_b;
    });
    return records;
}

uint64_t World::effort_saturated_steps(int dof) const {
    const Model& m = model();
    if (dof < 0 || dof >= static_cast<int>(m.dof_joints.size()))
        fail(SCP_ERR_INVALID_ARGUMENT, "DOF " + std::to_string(dof) + " is outside [0, " +
                                           std::to_string(m.dof_joints.size()) + ")");
    return impl_->saturated[m.dof_joints[dof]];
}

bool World::effort_saturated(int dof) const { return effort_saturated_steps(dof) > 0; }

void World::clear_contact_log() { impl_->clear_log(); }


void World::joint_positions(double* out) const {
    const Model& m = model();
    for (size_t d = 0; d < m.dof_joints.size(); ++d)
        out[d] = impl_->multibody->getJointPos(impl_->link_to_multibody[m.robot.joints[m.dof_joints[d]].child_link]);
}

void World::joint_velocities(double* out) const {
    const Model& m = model();
    for (size_t d = 0; d < m.dof_joints.size(); ++d)
        out[d] = impl_->multibody->getJointVel(impl_->link_to_multibody[m.robot.joints[m.dof_joints[d]].child_link]);
}

void World::drive_lags(double* out) const {
    const Model& m = model();
    const bool keeps_none = m.drives.velocity_only() && !impl_->position_actions();
    for (size_t d = 0; d < m.dof_joints.size(); ++d) {
        const int j = m.dof_joints[d];
        out[d] = keeps_none ? 0.0
                            : impl_->tracked_positions[j] -
                                  impl_->multibody->getJointPos(impl_->link_to_multibody[m.robot.joints[j].child_link]);
    }
}

namespace {

// The body of a 1-based id, refused by name when out of range.
const Body& checked_body(const Model& m, int body_id) {
    if (body_id < 1 || body_id > static_cast<int>(m.bodies.size()))
        fail(SCP_ERR_INVALID_ARGUMENT, "body id " + std::to_string(body_id) + " is outside [1, " +
                                           std::to_string(m.bodies.size()) + "]");
    return m.bodies[body_id - 1];
}

// The rigid body slot (Impl::objects) of a movable scene element.
size_t object_slot(const Model& m, int element) {
    for (size_t i = 0; i < m.object_elements.size(); ++i)
        if (m.object_elements[i] == element) return i;
    fail(SCP_ERR_INTERNAL, "movable element without a rigid body");
}

}  // namespace

std::pair<Eigen::Vector3d, Eigen::Vector3d> World::body_velocity(int body_id) const {
    const Model& m = model();
    const Body& body = checked_body(m, body_id);
    if (body.kind == SCP_BODY_ROBOT_LINK) {
        if (body.index != m.robot.root_link)
            fail(SCP_ERR_INVALID_ARGUMENT, "body_velocity: body " + std::to_string(body_id) + " ('" + body.name +
                                               "') is a robot link other than the root; only the root and movable "
                                               "objects have one");
        if (m.robot.fixed_base) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
        return {to_eigen(impl_->multibody->getBaseVel()), to_eigen(impl_->multibody->getBaseOmega())};
    }
    if (body.kind != SCP_BODY_MOVABLE) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    const btRigidBody& rigid = *impl_->objects[object_slot(m, body.index)];
    return {to_eigen(rigid.getLinearVelocity()), to_eigen(rigid.getAngularVelocity())};
}

Eigen::Isometry3d World::body_pose(int body_id) const {
    const Model& m = model();
    const Body& body = checked_body(m, body_id);
    if (body.kind == SCP_BODY_ROBOT_LINK) return impl_->link_frame(body.index);
    const SceneElement& element = m.scene.elements[body.index];
    if (!element.movable()) return scheduled_pose(element, impl_->time);
    const size_t slot = object_slot(m, body.index);
    return to_eigen(impl_->objects[slot]->getWorldTransform() * impl_->object_com_offsets[slot].inverse());
}

std::vector<std::pair<int, int>> World::contacts(double max_distance) const {
    std::vector<std::pair<int, int>> pairs;
    btDispatcher* dispatcher = impl_->dynamics->getDispatcher();
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
        const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
        bool touching = false;
        for (int p = 0; p < manifold->getNumContacts(); ++p)
            touching = touching || manifold->getContactPoint(p).getDistance() < max_distance;
        if (!touching) continue;
        int a = manifold->getBody0()->getUserIndex();
        int b = manifold->getBody1()->getUserIndex();
        if (a > b) std::swap(a, b);
        pairs.emplace_back(a, b);
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
}

Penetration World::deepest_penetration(bool include_support) const {
    Penetration deepest;
    btDispatcher* dispatcher = impl_->dynamics->getDispatcher();
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
        const btPersistentManifold* manifold = dispatcher->getManifoldByIndexInternal(i);
        for (int p = 0; p < manifold->getNumContacts(); ++p) {
            const double depth = -manifold->getContactPoint(p).getDistance();
            if (depth <= deepest.depth) continue;
            int a = manifold->getBody0()->getUserIndex();
            int b = manifold->getBody1()->getUserIndex();
            if (a > b) std::swap(a, b);
            if (!include_support && model().is_support_contact(a, b)) continue;
            deepest = {depth, a, b};
        }
    }
    return deepest;
}

}  // namespace scp
