#include "physics/generalized_stepper.h"

#include <LinearMath/btTransformUtil.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "physics/world_impl.h"

namespace scp {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

GeneralizedStepper::GeneralizedStepper(World::Impl& world) : world_(world), tree_(*world.multibody) {
    robot_dofs_ = tree_.dofs();

    int max_id = 0;
    for (const auto& object : world.objects) max_id = std::max(max_id, object->getUserIndex());
    object_of_body_id_.assign(max_id + 1, -1);
    for (size_t i = 0; i < world.objects.size(); ++i)
        object_of_body_id_[world.objects[i]->getUserIndex()] = static_cast<int>(i);
    object_velocity_.resize(world.objects.size());
    object_awake_.resize(world.objects.size());
}

GeneralizedStepper::Body GeneralizedStepper::body_of(const btCollisionObject* object) const {
    if (const auto* collider = btMultiBodyLinkCollider::upcast(object)) {
        if (robot_dofs_ == 0) return {};
        return {0, collider->m_link};
    }
    const int id = object->getUserIndex();
    if (id >= 0 && id < static_cast<int>(object_of_body_id_.size())) {
        const int index = object_of_body_id_[id];
        if (index >= 0 && object_awake_[index]) return {1 + index, -1};
    }
    return {};
}

int GeneralizedStepper::find(int node) {
    while (union_parent_[node] != node) node = union_parent_[node] = union_parent_[union_parent_[node]];
    return node;
}

Eigen::Vector3d GeneralizedStepper::known_velocity(const btCollisionObject* object, const Eigen::Vector3d& point) const {
    // A scheduled (kinematic) element moves at the velocity Bullet derived from its poses; static ones and
    // sleeping objects stand still.
    const btRigidBody* rigid = btRigidBody::upcast(object);
    if (!rigid || !rigid->isKinematicObject()) return Eigen::Vector3d::Zero();
    return to_eigen(rigid->getVelocityInLocalPoint(to_bt(point) - rigid->getCenterOfMassPosition()));
}

void GeneralizedStepper::add_force(const Body& body, const Eigen::Vector3d& point, const Eigen::Vector3d& direction,
                                   double scale, int row) {
    if (body.node < 0) return;
    double* entries = &rows_.jacobian(row, node_offset_[body.node]);
    if (body.node == 0) {
        tree_.add_point_force(body.link, point, direction, scale, entries);
        return;
    }
    const btRigidBody& rigid = *world_.objects[body.node - 1];
    const Eigen::Vector3d arm = point - to_eigen(rigid.getCenterOfMassPosition());
    const Eigen::Vector3d torque = arm.cross(direction) * scale;
    for (int i = 0; i < 3; ++i) {
        entries[i] += torque[i];
        entries[3 + i] += direction[i] * scale;
    }
}

void GeneralizedStepper::add_contact_rows(btPersistentManifold& manifold, double dt) {
    const btContactSolverInfo& info = world_.dynamics->getSolverInfo();
    const btCollisionObject* object_a = manifold.getBody0();
    const btCollisionObject* object_b = manifold.getBody1();
    const Body a = body_of(object_a), b = body_of(object_b);
    const double warm = world_.model->options.solver_warm_start;
    for (int p = 0; p < manifold.getNumContacts(); ++p) {
        btManifoldPoint& point = manifold.getContactPoint(p);
        if (point.getDistance() > manifold.getContactProcessingThreshold()) continue;
        const Eigen::Vector3d normal = to_eigen(point.m_normalWorldOnB);  // from B to A
        const Eigen::Vector3d on_a = to_eigen(point.getPositionWorldOnA());
        const Eigen::Vector3d on_b = to_eigen(point.getPositionWorldOnB());
        const Eigen::Vector3d known = known_velocity(object_a, on_a) - known_velocity(object_b, on_b);

        // Bullet's multibody contact row: error reduction erp2 and the global CFM, or the point's own.
        double erp = info.m_erp2, cfm = info.m_globalCfm;
        if (point.m_contactPointFlags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
            if (point.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = point.m_contactCFM;
            if (point.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = point.m_contactERP;
        } else if (point.m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
            const double denominator = std::max<double>(
                dt * point.m_combinedContactStiffness1 + point.m_combinedContactDamping1, SIMD_EPSILON);
            cfm = 1.0 / denominator;
            erp = dt * point.m_combinedContactStiffness1 / denominator;
        }
        // A point still apart may close its gap in this step but not overshoot; an overlap is pushed out at erp.
        const double distance = point.getDistance() + info.m_linearSlop;
        const double normal_target = (distance > 0.0 ? -distance / dt : -distance * erp / dt) - normal.dot(known);
        const int normal_row = rows_.add(RowKind::Unilateral, normal_target, cfm / dt, 0.0,
                                         warm * std::max(0.0, static_cast<double>(point.m_appliedImpulse)));
        add_force(a, on_a, normal, 1.0, normal_row);
        add_force(b, on_b, normal, -1.0, normal_row);
        ++world_.counters.contact_rows;
        const double mu = point.m_combinedFriction;
        if (mu <= 0.0) {  // frictionless (the casters): no friction rows at all
            point_rows_.push_back({&point, normal_row, -1});
            continue;
        }
        // Bullet's friction: two directions (btPlaneSpace1 of the normal), each bounded by mu times the normal's
        // impulse, with the friction rows' compliance (friction_stiffness: what keeps two wheels on one axle from
        // fighting) and, where a link asks for it, a friction anchor pulling the point back at frictionERP.
        btPlaneSpace1(point.m_normalWorldOnB, point.m_lateralFrictionDir1, point.m_lateralFrictionDir2);
        point.m_lateralFrictionDir1.normalize();
        point.m_lateralFrictionDir2.normalize();
        const bool anchor = point.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR;
        const double previous[2] = {point.m_appliedImpulseLateral1, point.m_appliedImpulseLateral2};
        int first_friction = -1;
        for (int k = 0; k < 2; ++k) {
            const Eigen::Vector3d tangent = to_eigen(k == 0 ? point.m_lateralFrictionDir1 : point.m_lateralFrictionDir2);
            const double drift = anchor ? (on_a - on_b).dot(tangent) : 0.0;
            const double target = -drift * info.m_frictionERP / dt - tangent.dot(known);
            const int row = rows_.add_friction(target, info.m_frictionCFM / dt, mu, normal_row, warm * previous[k]);
            add_force(a, on_a, tangent, 1.0, row);
            add_force(b, on_b, tangent, -1.0, row);
            if (k == 0) first_friction = row;
        }
        world_.counters.friction_rows += 2;
        point_rows_.push_back({&point, normal_row, first_friction});
    }
}

void GeneralizedStepper::solve_island(const std::vector<int>& nodes, int root, double dt) {
    const auto setup_started = Clock::now();
    const btContactSolverInfo& info = world_.dynamics->getSolverInfo();
    int dofs = 0;
    for (int node : nodes) {
        node_offset_[node] = dofs;
        dofs += node == 0 ? robot_dofs_ : 6;
    }
    mass_.setZero(dofs, dofs);
    free_velocity_.resize(dofs);
    for (int node : nodes) {
        const int offset = node_offset_[node];
        if (node == 0) {
            mass_.topLeftCorner(robot_dofs_, robot_dofs_) = tree_.mass_matrix();
            free_velocity_.head(robot_dofs_) = robot_velocity_;
            continue;
        }
        const btRigidBody& rigid = *world_.objects[node - 1];
        const Eigen::Matrix3d rotation = to_eigen(rigid.getWorldTransform()).linear();
        mass_.block<3, 3>(offset, offset) =
            rotation * to_eigen(rigid.getLocalInertia()).asDiagonal() * rotation.transpose();
        mass_.block<3, 3>(offset + 3, offset + 3) = Eigen::Matrix3d::Identity() / rigid.getInvMass();
        free_velocity_.segment<6>(offset) = object_velocity_[node - 1];
    }

    rows_.clear(dofs);
    point_rows_.clear();
    joint_rows_.clear();
    const double warm = world_.model->options.solver_warm_start;
    if (node_offset_[0] >= 0) {
        // Motors: Bullet's velocity motor row (target kp erp (q* - q) / dt + v + kd (v* - v), impulse within
        // +-max); joint limits: a one-sided row once a joint reaches a limit, pushing back at erp.
        const RobotDesc& robot = world_.model->robot;
        for (size_t j = 0; j < robot.joints.size(); ++j) {
            if (!world_.motors[j]) continue;
            const int link = world_.link_to_multibody[robot.joints[j].child_link];
            const int dof = tree_.dof_of_link(link);
            const double q = world_.multibody->getJointPos(link);
            const double v = free_velocity_[dof];
            JointRows entry{static_cast<int>(j), -1, -1, -1};
            const DriveMotor& motor = *world_.motors[j];
            if (motor.getMaxAppliedImpulse() > 0.0) {
                const double target = motor.position_gain() * motor.getErp() * (motor.desired_position() - q) / dt +
                                      v + motor.velocity_gain() * (motor.desired_velocity() - v);
                entry.motor = rows_.add(RowKind::Bounded, target, 0.0, motor.getMaxAppliedImpulse(),
                                        warm * world_.motors[j]->getAppliedImpulse(0));
                rows_.jacobian(entry.motor, dof) = 1.0;
                ++world_.counters.joint_rows;
            }
            if (auto* limit = world_.limits[j].get()) {
                const RobotJoint& joint = robot.joints[j];
                const double penetrations[2] = {q - joint.lower, joint.upper - q};
                for (int side = 0; side < 2; ++side) {
                    const double penetration = penetrations[side];
                    if (penetration > 0.0) continue;
                    const double erp =
                        penetration > info.m_splitImpulsePenetrationThreshold ? info.m_erp : info.m_erp2;
                    const int row = rows_.add(RowKind::Unilateral, -penetration * erp / dt, 0.0, 0.0,
                                              warm * limit->getAppliedImpulse(side));
                    rows_.jacobian(row, dof) = side == 0 ? 1.0 : -1.0;
                    (side == 0 ? entry.lower_limit : entry.upper_limit) = row;
                    ++world_.counters.joint_rows;
                }
            }
            joint_rows_.push_back(entry);
        }
    }
    for (size_t m = 0; m < manifolds_.size(); ++m)
        if (manifold_island_[m] == root) add_contact_rows(*manifolds_[m], dt);

    rows_.index_nonzeros();
    newton_.prepare(mass_);
    // Rows Bullet solves without constraint force mixing (motors, limits, rigid contacts) still get
    // a regularisation, a small fraction of their inverse effective mass (a velocity error of that fraction of
    // the velocity change their impulse makes): it keeps the Newton system positive definite whatever the rows.
    const double softness = world_.model->options.generalized_softness;
    for (int i = 0; i < rows_.rows(); ++i)
        rows_.regularization[i] =
            std::max(rows_.regularization[i], softness * newton_.inverse_effective_mass(rows_.jacobian, i));
    world_.counters.setup_s += seconds_since(setup_started);

    const auto solve_started = Clock::now();
    const NewtonResult result = newton_.solve(free_velocity_, rows_, newton_options_, velocity_, impulse_);
    world_.counters.iterate_s += seconds_since(solve_started);
    ++world_.counters.island_solves;
    world_.counters.iterations += result.iterations;
    if (!result.converged) ++world_.counters.unconverged_solves;

    for (int node : nodes) {
        if (node == 0) robot_velocity_ = velocity_.head(robot_dofs_);
        else object_velocity_[node - 1] = velocity_.segment<6>(node_offset_[node]);
    }
    // Impulses back where Bullet keeps them: the contact log, the saturation count and the next warm start
    // read them there.
    for (const PointRows& entry : point_rows_) {
        btManifoldPoint& point = *entry.point;
        point.m_appliedImpulse = impulse_[entry.normal];
        point.m_appliedImpulseLateral1 = entry.friction >= 0 ? impulse_[entry.friction] : 0.0;
        point.m_appliedImpulseLateral2 = entry.friction >= 0 ? impulse_[entry.friction + 1] : 0.0;
    }
    for (const JointRows& entry : joint_rows_) {
        world_.motors[entry.joint]->internalSetAppliedImpulse(0, entry.motor >= 0 ? impulse_[entry.motor] : 0.0);
        if (auto* limit = world_.limits[entry.joint].get()) {
            limit->internalSetAppliedImpulse(0, entry.lower_limit >= 0 ? impulse_[entry.lower_limit] : 0.0);
            limit->internalSetAppliedImpulse(1, entry.upper_limit >= 0 ? impulse_[entry.upper_limit] : 0.0);
        }
    }
    for (int node : nodes) node_offset_[node] = -1;
}

void GeneralizedStepper::integrate(double dt) {
    btMultiBody& body = *world_.multibody;
    if (robot_dofs_ > 0) {
        if (tree_.base_dofs() > 0) {
            const btVector3 omega = to_bt(Eigen::Vector3d(robot_velocity_.head<3>()));
            const btVector3 linear = to_bt(Eigen::Vector3d(robot_velocity_.segment<3>(3)));
            btTransform next;
            btTransformUtil::integrateTransform(body.getBaseWorldTransform(), linear, omega, dt, next);
            body.setBaseWorldTransform(next);
            body.setBaseOmega(omega);
            body.setBaseVel(linear);
        }
        for (int k = 0; k < body.getNumLinks(); ++k) {
            const double qd = robot_velocity_[tree_.dof_of_link(k)];
            body.setJointPos(k, body.getJointPos(k) + dt * qd);
            body.setJointVel(k, qd);
        }
        body.forwardKinematics(world_.scratch_rotations, world_.scratch_origins);
        body.updateCollisionObjectWorldTransforms(world_.scratch_rotations, world_.scratch_origins);
    }
    for (size_t i = 0; i < world_.objects.size(); ++i) {
        if (!object_awake_[i]) continue;
        btRigidBody& rigid = *world_.objects[i];
        rigid.setAngularVelocity(to_bt(Eigen::Vector3d(object_velocity_[i].head<3>())));
        rigid.setLinearVelocity(to_bt(Eigen::Vector3d(object_velocity_[i].tail<3>())));
        btTransform next;
        rigid.predictIntegratedTransform(dt, next);
        rigid.proceedToTransform(next);
    }
}

void GeneralizedStepper::step(double dt) {
    CountingDynamicsWorld& dynamics = *world_.dynamics;
    dynamics.saveKinematicState(dt);
    dynamics.performDiscreteCollisionDetection();  // timed as collision_s
    dynamics.update_islands();                     // Bullet's sleeping and waking, by its islands

    const auto setup_started = Clock::now();
    const Eigen::Vector3d gravity(0.0, 0.0, -world_.model->options.gravity);
    const size_t object_count = world_.objects.size();
    for (size_t i = 0; i < object_count; ++i) object_awake_[i] = world_.objects[i]->isActive();
    // Unconstrained velocities: the robot's from its mass matrix and bias forces, the objects' under gravity
    // with Bullet's implicit gyroscopic term.
    if (robot_dofs_ > 0) {
        tree_.update(*world_.multibody, gravity);
        robot_factor_.compute(tree_.mass_matrix());
        robot_velocity_ = tree_.velocity() - dt * robot_factor_.solve(tree_.bias());
    }
    for (size_t i = 0; i < object_count; ++i) {
        if (!object_awake_[i]) continue;
        btRigidBody& rigid = *world_.objects[i];
        const btVector3 omega = rigid.getAngularVelocity() + rigid.computeGyroscopicImpulseImplicit_Body(dt);
        object_velocity_[i] << to_eigen(omega), to_eigen(rigid.getLinearVelocity()) + dt * gravity;
    }

    // Islands: the robot and the awake objects, joined by their contacts.
    const int nodes = 1 + static_cast<int>(object_count);
    union_parent_.resize(nodes);
    for (int n = 0; n < nodes; ++n) union_parent_[n] = n;
    node_offset_.assign(nodes, -1);
    manifolds_.clear();
    manifold_island_.clear();
    btDispatcher& dispatcher = *dynamics.getDispatcher();
    for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
        btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
        if (manifold->getNumContacts() == 0) continue;
        const Body a = body_of(manifold->getBody0()), b = body_of(manifold->getBody1());
        if (a.node < 0 && b.node < 0) continue;
        manifolds_.push_back(manifold);
        manifold_island_.push_back(a.node >= 0 ? a.node : b.node);  // a node of it for now, its root below
        if (a.node >= 0 && b.node >= 0) union_parent_[find(a.node)] = find(b.node);
    }
    // An island is solved where it has rows: contacts, or the robot's motors and limits.
    has_rows_.assign(nodes, 0);
    for (int& island : manifold_island_) has_rows_[island = find(island)] = 1;
    if (robot_dofs_ > 0) has_rows_[find(0)] = 1;
    // Its members: the robot and the awake objects with its root, in root order and within it in node order.
    island_order_.clear();
    for (int n = 0; n < nodes; ++n) {
        const int root = find(n);
        if (has_rows_[root] && (n == 0 ? robot_dofs_ > 0 : object_awake_[n - 1] != 0)) island_order_.push_back({root, n});
    }
    std::sort(island_order_.begin(), island_order_.end());
    world_.counters.setup_s += seconds_since(setup_started);

    for (size_t first = 0; first < island_order_.size();) {
        size_t last = first;
        members_.clear();
        while (last < island_order_.size() && island_order_[last].first == island_order_[first].first)
            members_.push_back(island_order_[last++].second);
        solve_island(members_, island_order_[first].first, dt);
        first = last;
    }
    integrate(dt);
    dynamics.update_sleeping(dt);
}

}  // namespace scp
