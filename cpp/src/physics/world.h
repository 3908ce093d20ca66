// A mutable simulation of one Model: the robot as a Bullet multibody with a velocity motor per movable joint,
// static furniture, dynamic objects. Bullet types stay behind the Impl so the renderer never sees them.
#pragma once

#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "model/model.h"
#include "physics/physics_counters.h"

namespace scp {

struct SamplerOptions {
    bool near_furniture = true;
    double min_gap = 0.05;
    double max_gap = 0.45;
    double yaw_noise_deg = 30.0;
    double joint_limit_margin_s = 0.5;
    double settle_s = 0.5;
    int max_attempts = 5000;
    // Reach starts: the gripper within [reach_min, reach_max] m of a movable object or a furniture top edge.
    bool reach = false;
    double reach_min = 0.05;
    double reach_max = 0.30;
    bool reach_objects_only = false;  // reach starts near movable objects only (not fixtures or furniture edges)
};

// A pair of bodies that touched while the log ran: a robot link and a scene element or another robot link.
struct ContactRecord {
    int body_a = 0;            // smaller body id (always a robot link)
    int body_b = 0;
    int first_step = 0;        // physics step (counted from the last clear) in which they first touched
    bool support = false;      // a wheel or caster on the floor (Model::is_support_contact), not the scene
    double max_impulse = 0.0;  // largest normal impulse summed over the pair's contact points in one step, N s
};

// The deepest overlap of two bodies in the last collision pass (body ids, a < b; 0 and 0 for none).
struct Penetration {
    double depth = 0.0;  // m
    int body_a = 0;
    int body_b = 0;
};

class World {
public:
    explicit World(std::shared_ptr<const Model> model);
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    const Model& model() const;
    const std::shared_ptr<const Model>& model_ptr() const;

    void reset();
    // One action per DOF in [-1, 1], held for steps_per_action physics steps.
    void step(const double* actions, size_t count);

    // Holds every DOF still until each acceleration-limited drive (under position actions: every drive) has
    // reached its commanded position (or max_steps physics steps have passed); returns the steps taken. Under
    // velocity actions, drives without an acceleration limit keep no lag to make up, so a robot without such
    // drives takes 0 steps.
    int settle(int max_steps);

    size_t state_size() const;
    // Writes the state, then restores it at once so the live world drops its contact caches too.
    void get_state(uint8_t* buffer, size_t size);
    void set_state(const uint8_t* buffer, size_t size);
    // The robot part of a state of another model with the same robot fingerprint (a scene and its control):
    // time, base, joints, drives and link activation; the objects go where this world's scene puts them.
    void set_robot_state(const Model& source, const uint8_t* buffer, size_t size);
    // Throws exactly what set_state would for a bad buffer, without changing the world.
    void check_state(const uint8_t* buffer, size_t size) const;
    // Writes the checksum of an edited state's payload into its header (tests and tools that edit states).
    static void reseal_state(uint8_t* buffer, size_t size);

    void sample_start(uint64_t seed, const SamplerOptions& options);

    // Every pair that touched since the last clear, sorted by body ids. Setting or sampling a state, a reset
    // and clear_contact_log() start a new log.
    std::vector<ContactRecord> contact_log() const;
    // Whether a DOF's drive gave its full effort in some physics step since the last clear.
    bool effort_saturated(int dof) const;
    // Physics steps since the log was cleared in which the DOF's drive gave its full effort.
    uint64_t effort_saturated_steps(int dof) const;
    void clear_contact_log();

    void joint_positions(double* out) const;
    void joint_velocities(double* out) const;
    // Per DOF: the drive's commanded position minus the joint's position, where the drive keeps one (the
    // integral of velocity targets within its lag bound, a position action's target, a trajectory's reference);
    // 0 where it keeps none (the paper profile's pure velocity control under velocity actions).
    void drive_lags(double* out) const;
    // Linear and angular velocity (world frame) of the robot's root link (at its centre of mass) or of a movable
    // object (at its centre of mass); zero for a static element and a fixed base. Other robot links are refused.
    std::pair<Eigen::Vector3d, Eigen::Vector3d> body_velocity(int body_id) const;
    // Frame of a body (1-based id): robot link frame as in the URDF, scene element frame as in the scene file.
    Eigen::Isometry3d body_pose(int body_id) const;
    // Body-id pairs (a < b) with a contact point closer than max_distance, from the last collision pass.
    std::vector<std::pair<int, int>> contacts(double max_distance = 1e-3) const;
    // The deepest overlap of any two bodies now; include_support false: not the robot's support on the floor.
    Penetration deepest_penetration(bool include_support) const;
    double time() const;
    // Work done by the physics since creation or the last reset (not part of the state).
    PhysicsCounters physics_counters() const;
    void reset_physics_counters();

    struct Impl;
    // The Bullet objects behind this world (physics/world_impl.h): for the physics layer and its own tests.
    Impl& internals() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

// Fills the physics-derived fields of a freshly loaded model (model_physics.cpp): robot link pairs that touch
// in the zero pose (excluded from collision) and those the multibody never collides, the support links, the
// state size. No World is built for it.
void finish_model_physics(Model& model);
// Bytes of a world state of this model (layout in world_state.cpp).
size_t state_size_of(const Model& model);

}  // namespace scp
