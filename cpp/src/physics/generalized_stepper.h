// The generalized-coordinate solver (scp_model_options.solver = SCP_SOLVER_GENERALIZED): one physics step of a
// World with the robot in its generalized coordinates (TreeDynamics) and each awake movable object as a 6-DOF
// free body, on Bullet's collision detection, island bookkeeping and sleeping. Per island (the robot with what
// it touches, or objects touching each other) the contact, joint-limit and motor rows form one Jacobian in those
// coordinates, solved by ConstraintNewton, warm-started from the last step's impulses. The rows are the ones
// Bullet's multibody solver forms (targets, error reduction, constraint force mixing), so the two solve the same
// complementarity problem up to the regularisation of the rows Bullet keeps rigid (generalized_softness) and the
// friction limit: a box on every contact here, where sequential impulse bounds a robot contact's two friction
// impulses jointly by a circle (the same problem as sequential impulse with friction_shape box); the velocities
// are integrated semi-implicitly, as Bullet does.
#pragma once

#include <Eigen/Core>

#include <utility>
#include <vector>

#include "physics/constraint_newton.h"
#include "physics/stepper.h"
#include "physics/tree_dynamics.h"
#include "physics/world.h"

class btCollisionObject;
class btPersistentManifold;
class btManifoldPoint;

namespace scp {

class GeneralizedStepper final : public Stepper {
public:
    // The model has no rolling or spinning friction (load_model refuses it under this solver).
    explicit GeneralizedStepper(World::Impl& world);
    void step(double dt) override;

private:
    struct Body {       // where a collision object's motion lives in this step
        int node = -1;  // -1: static or kinematic (its velocity known); 0: the robot; 1 + i: object i
        int link = -1;  // robot: multibody link (-1 the base)
    };
    Body body_of(const btCollisionObject* object) const;
    int find(int node);
    // nodes: the island's members, in node order; root: its union-find root.
    void solve_island(const std::vector<int>& nodes, int root, double dt);
    void add_contact_rows(btPersistentManifold& manifold, double dt);
    // Adds +scale times the generalized force of a unit force along `direction` at `point` to row `row`.
    void add_force(const Body& body, const Eigen::Vector3d& point, const Eigen::Vector3d& direction, double scale,
                   int row);
    Eigen::Vector3d known_velocity(const btCollisionObject* object, const Eigen::Vector3d& point) const;
    void integrate(double dt);

    World::Impl& world_;
    TreeDynamics tree_;
    ConstraintNewton newton_;
    NewtonOptions newton_options_;
    Eigen::LLT<Eigen::MatrixXd> robot_factor_;
    std::vector<int> object_of_body_id_;  // body id -> object index, -1 for others

    // Per step.
    int robot_dofs_ = 0;
    Eigen::VectorXd robot_velocity_;        // after the step
    std::vector<Eigen::Matrix<double, 6, 1>> object_velocity_;  // (omega, v_com) after the step
    std::vector<char> object_awake_;
    std::vector<int> union_parent_;
    std::vector<btPersistentManifold*> manifolds_;  // those with contacts and a dynamic body
    std::vector<int> manifold_island_;              // per manifold: its island's root
    std::vector<char> has_rows_;                    // per root
    std::vector<std::pair<int, int>> island_order_;  // (root, node) of every node solved this step, sorted
    std::vector<int> members_;

    // Per island.
    std::vector<int> node_offset_;  // per node: first dof in the island, -1 if not in it
    Eigen::MatrixXd mass_;
    Eigen::VectorXd free_velocity_;
    Eigen::VectorXd velocity_;
    Eigen::VectorXd impulse_;
    ConstraintRows rows_;
    struct PointRows {  // the rows of one contact point, to hand the impulses back
        btManifoldPoint* point;
        int normal;
        int friction;  // the first of its two friction rows, -1 if frictionless
    };
    std::vector<PointRows> point_rows_;
    struct JointRows {
        int joint;
        int motor;        // -1 if none
        int lower_limit;  // -1 if inactive
        int upper_limit;
    };
    std::vector<JointRows> joint_rows_;
};

}  // namespace scp
