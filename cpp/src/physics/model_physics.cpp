// What a model's physics needs to know about its robot before any World exists, computed once when the model
// is built (MuJoCo's compiled model) from the URDF and Bullet's collision detection alone: the link pairs that
// touch in the zero pose, the pairs the multibody never collides, the links the robot stands on, the state size.
#include <algorithm>

#include "model/kinematics.h"
#include "physics/bullet_eigen.h"
#include "physics/collision_shapes.h"
#include "physics/world.h"

namespace scp {
namespace {

// Links that touch in the zero pose (e.g. a finger inside its gripper) would fight forever: they are excluded.
constexpr double kTouching = 0.005;
// Links within this of the floor in the zero pose at rest are the robot's support (wheels, casters).
constexpr double kNearFloor = 0.01;

// The multibody link (a carrier) that moves a URDF link, and that carrier's parent in the multibody tree.
struct CarrierTree {
    const Model& model;
    int carrier(int link) const { return model.carried.carrier[link]; }
    int parent_carrier(int carrier_link) const {
        const int joint = model.robot.links[carrier_link].parent_joint;
        return joint < 0 ? -1 : carrier(model.robot.joints[joint].parent_link);
    }
    // Bullet's multibody never collides a link with its parent (setup with disableParentCollision).
    bool adjacent(int a, int b) const {
        const int ca = carrier(a), cb = carrier(b);
        return ca != cb && (parent_carrier(cb) == ca || parent_carrier(ca) == cb);
    }
};

// Robot link pairs the World would test for contact: self-collision on, different carriers, not adjacent.
class RobotPairFilter : public btOverlapFilterCallback {
public:
    explicit RobotPairFilter(const CarrierTree& tree) : tree_(tree) {}
    bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override {
        const int link_a = static_cast<const btCollisionObject*>(a->m_clientObject)->getUserIndex() - 1;
        const int link_b = static_cast<const btCollisionObject*>(b->m_clientObject)->getUserIndex() - 1;
        return tree_.carrier(link_a) != tree_.carrier(link_b) && !tree_.adjacent(link_a, link_b);
    }

private:
    const CarrierTree& tree_;
};

std::vector<std::pair<int, int>> touching_link_pairs(const Model& model, const std::vector<Eigen::Isometry3d>& frames,
                                                     const CarrierTree& tree) {
    if (!model.options.self_collision) return {};
    btDefaultCollisionConfiguration configuration;
    btCollisionDispatcher dispatcher(&configuration);
    btDbvtBroadphase broadphase;
    btCollisionWorld world(&dispatcher, &broadphase, &configuration);
    RobotPairFilter filter(tree);
    world.getPairCache()->setOverlapFilterCallback(&filter);
    CollisionShapes shapes;
    std::vector<std::unique_ptr<btCollisionObject>> objects;
    for (size_t link = 0; link < model.robot.links.size(); ++link) {
        if (model.robot.links[link].collisions.empty()) continue;
        auto object = std::make_unique<btCollisionObject>();
        object->setCollisionShape(shapes.compound(model.robot.links[link].collisions, Eigen::Isometry3d::Identity()));
        object->setWorldTransform(to_bt(frames[link]));
        object->setUserIndex(model.robot_body_id(static_cast<int>(link)));
        world.addCollisionObject(object.get());
        objects.push_back(std::move(object));
    }
    world.performDiscreteCollisionDetection();
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
        const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(i);
        bool touching = false;
        for (int p = 0; p < manifold->getNumContacts(); ++p)
            touching = touching || manifold->getContactPoint(p).getDistance() < kTouching;
        if (!touching) continue;
        int a = manifold->getBody0()->getUserIndex(), b = manifold->getBody1()->getUserIndex();
        if (a > b) std::swap(a, b);
        pairs.emplace_back(a, b);
    }
    for (auto& object : objects) world.removeCollisionObject(object.get());
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    return pairs;
}

// Links whose collision shapes reach within kNearFloor of the floor, with the robot at rest in its zero pose.
std::vector<int> support_links(const Model& model, const std::vector<double>& zero) {
    const RobotDesc& robot = model.robot;
    Eigen::Isometry3d root = robot.fixed_base ? robot.fixed_base_origin : Eigen::Isometry3d::Identity();
    if (!robot.fixed_base)
        root.translation().z() = resting_base_height(model, link_frames(robot, Eigen::Isometry3d::Identity(), zero));
    const std::vector<Eigen::Isometry3d> frames = link_frames(robot, root, zero);
    std::vector<int> links;
    for (size_t link = 0; link < robot.links.size(); ++link)
        if (!robot.links[link].collisions.empty() &&
            link_collision_bounds(robot.links[link], frames[link]).min().z() < kNearFloor)
            links.push_back(model.robot_body_id(static_cast<int>(link)));
    return links;
}

}  // namespace

void finish_model_physics(Model& model) {
    const RobotDesc& robot = model.robot;
    const CarrierTree tree{model};
    const std::vector<double> zero = zero_joint_positions(robot);
    const std::vector<Eigen::Isometry3d> frames = link_frames(robot, Eigen::Isometry3d::Identity(), zero);
    model.excluded_link_pairs = touching_link_pairs(model, frames, tree);
    model.never_colliding_link_pairs.clear();
    for (size_t a = 0; a < robot.links.size(); ++a)
        for (size_t b = a + 1; b < robot.links.size(); ++b)
            if (!robot.links[a].collisions.empty() && !robot.links[b].collisions.empty() &&
                tree.adjacent(static_cast<int>(a), static_cast<int>(b)))
                model.never_colliding_link_pairs.emplace_back(model.robot_body_id(static_cast<int>(a)),
                                                              model.robot_body_id(static_cast<int>(b)));
    model.never_colliding_link_pairs.insert(model.never_colliding_link_pairs.end(), model.excluded_link_pairs.begin(),
                                            model.excluded_link_pairs.end());
    std::sort(model.never_colliding_link_pairs.begin(), model.never_colliding_link_pairs.end());
    model.never_colliding_link_pairs.erase(
        std::unique(model.never_colliding_link_pairs.begin(), model.never_colliding_link_pairs.end()),
        model.never_colliding_link_pairs.end());
    model.state_size = state_size_of(model);
    model.support_links = support_links(model, zero);
}

}  // namespace scp
