// The immutable description of what a world simulates: one robot (from URDF), one scene (from JSON) and the
// options that fix the physics. Built once, then shared read-only by every world and renderer.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/carried_links.h"
#include "model/drives.h"
#include "model/model_options.h"
#include "model/grip_point.h"
#include "scpcore/scpcore.h"

namespace scp {

using Colour = std::array<float, 3>;

enum class ShapeType { Box, Cylinder, Sphere, Mesh };

// A decoded RGBA image, rows bottom-up (OpenGL's texture order: v = 0 is the image's last row).
struct Texture {
    std::string source;  // its file, or "MESH_FILE#N" for the Nth texture embedded in a mesh file
    int width = 0;
    int height = 0;
    std::vector<uint8_t> rgba;
};

// Triangles read from a mesh file, in the frame of the shape that uses it (URDF scale applied), with their
// appearance where the file has one.
struct TriangleMesh {
    std::string path;
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::array<uint32_t, 3>> triangles;
    // One per vertex, or empty: texture coordinates (first UV channel) and diffuse colours (the material's, or
    // the file's vertex colours).
    std::vector<std::array<float, 2>> uvs;
    std::vector<Colour> colours;
    // Consecutive runs of triangles (one per sub-mesh, in order, covering all) and the texture each is drawn
    // with (an index into textures, -1 for none).
    struct Part {
        uint32_t first_triangle = 0;
        uint32_t triangle_count = 0;
        int texture = -1;
    };
    std::vector<Part> parts;
    std::vector<std::shared_ptr<const Texture>> textures;
    bool has_own_colours = false;  // some sub-mesh has a material of its own or vertex colours
};

// A shape in its owner's frame. Box: full extents in size; cylinder: axis along local z; mesh: its triangles
// (collisions use their convex hull, as pybullet does for moving bodies).
struct Shape {
    ShapeType type = ShapeType::Box;
    Eigen::Vector3d size = Eigen::Vector3d::Zero();
    double radius = 0.0;
    double length = 0.0;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    Colour colour{0.7f, 0.7f, 0.7f};
    std::shared_ptr<const TriangleMesh> mesh;  // ShapeType::Mesh only
    // A diffuse texture (URDF <material><texture>, a scene part's "texture"): on a mesh with texture
    // coordinates by them, on a primitive projected onto each face along its normal, one image per
    // texture_size metres.
    std::shared_ptr<const Texture> texture;
    double texture_size = 1.0;
};

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

struct RobotLink {
    std::string name;
    int line = 0;                 // line of <link> in the URDF, for messages
    double mass = 0.0;
    // Inertial frame in the link frame, rotated onto the principal axes so the inertia is diagonal.
    Eigen::Isometry3d inertial_frame = Eigen::Isometry3d::Identity();
    Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();
    std::vector<Shape> visuals;
    std::vector<Shape> collisions;
    // Bullet's URDF extension <contact> with <lateral_friction>, <rolling_friction>, <spinning_friction>.
    double friction = 0.8;
    double rolling_friction = 0.0;
    double spinning_friction = 0.0;
    // <contact><friction_anchor/></contact> (as in pybullet): contact points on this link keep their place while
    // friction holds them and friction corrects positional drift, so a wheel at rest does not creep.
    bool friction_anchor = false;
    // <contact><stiffness value=".."/><damping value=".."/></contact> (as in pybullet): a compliant contact,
    // N/m and N s/m; 0: rigid.
    double contact_stiffness = 0.0;
    double contact_damping = 0.0;
    int parent_joint = -1;        // index into RobotDesc::joints, -1 for the root
};

struct RobotJoint {
    std::string name;
    int line = 0;
    JointType type = JointType::Fixed;
    int parent_link = -1;
    int child_link = -1;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child joint frame in the parent link frame
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();           // unit, in the joint frame
    bool has_limits = false;
    double lower = 0.0;
    double upper = 0.0;
    double max_velocity = 0.0;
    double max_effort = 0.0;
    // scpcore's URDF extension <drive max_acceleration=".."/> (rad/s^2 or m/s^2): the most the joint's drive
    // accelerates it (its controller and reflected rotor inertia). 0: as fast as the effort allows.
    double max_acceleration = 0.0;
};

struct RobotDesc {
    std::string name;
    std::string source_path;
    std::vector<RobotLink> links;    // URDF file order; body id = index + 1
    std::vector<RobotJoint> joints;  // URDF file order
    int root_link = -1;              // the multibody base; a URDF "world" link is not a body
    bool fixed_base = false;         // root welded to the world: a fixed joint from link "world", or asked for
    Eigen::Isometry3d fixed_base_origin = Eigen::Isometry3d::Identity();  // root frame in the scene at reset
    bool world_joint = false;        // the URDF bolts the root to "world" itself: it stays where the URDF puts it
    std::vector<int> topological_links;  // root first, every parent before its children
    // Defaults the loader filled in for what the file leaves out, each naming its link or joint and line.
    std::vector<std::string> warnings;
};

// The category is the scene's ground truth for object discovery: Object is movable (it has a mass); the others
// are static. Fixture: a static item that looks like an object (a bolted lamp, a built-in appliance).
enum class SceneCategory { Floor, Wall, Furniture, Fixture, Object };

// A change of a static element over simulated time, whatever the robot does (a screen changing colour, a
// swinging door): something a start-versus-end comparison mistakes for an effect of the robot. Evaluated in
// model/schedule.h.
enum class ScheduleKind { None, Recolour, Slide, Swing };

struct Schedule {
    ScheduleKind kind = ScheduleKind::None;
    double period = 0.0;           // s
    double phase = 0.0;            // in periods
    Colour colour{0.0f, 0.0f, 0.0f};                       // Colour: blended towards at the wave's peak
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();       // unit; Slide: scene frame, Swing: element frame
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero();       // Swing: a point of the axis, element frame
    double amplitude = 0.0;        // Slide: m, Swing: rad
    bool moves() const { return kind == ScheduleKind::Slide || kind == ScheduleKind::Swing; }
};

struct SceneElement {
    std::string name;
    SceneCategory category = SceneCategory::Furniture;
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    std::vector<Shape> parts;
    double mass = 0.0;            // movable objects only
    double friction = 0.8;
    Schedule schedule;            // furniture and fixtures only
    bool movable() const { return category == SceneCategory::Object; }
    bool scheduled() const { return schedule.kind != ScheduleKind::None; }
};

struct Room {
    std::string name;
    Eigen::Vector2d min = Eigen::Vector2d::Zero();
    Eigen::Vector2d max = Eigen::Vector2d::Zero();
};

struct SceneDesc {
    std::string name;
    std::string source_path;
    std::vector<SceneElement> elements;  // file order: static elements, then objects
    std::vector<Room> rooms;
};

struct Body {
    std::string name;
    scp_body_kind kind = SCP_BODY_STATIC;
    int index = -1;  // robot link index or scene element index
};

struct Model {
    ModelOptions options;
    RobotDesc robot;
    SceneDesc scene;
    std::vector<int> dof_joints;       // joint index per DOF
    std::vector<Body> bodies;          // body id - 1
    std::vector<int> object_elements;  // scene element index per movable object
    std::vector<int> object_body_ids;
    int camera_link = -1;
    int camera_body_id = 0;
    Eigen::Isometry3d camera_offset = Eigen::Isometry3d::Identity();  // camera pose in the camera link's frame
    // What the model filled in or left out of the robot file, one line each (the loader's and the DOF choice's).
    std::vector<std::string> warnings;
    DriveSetup drives;  // the drive profile as applied to robot (its limits already changed there)
    GripPoint grip;     // where tasks measure the gripper; not physics, so not in the fingerprints
    uint64_t fingerprint = 0;
    // The robot file, DOFs and physics options without the scene: equal values take each other's robot states.
    uint64_t robot_fingerprint = 0;
    // Robot link pairs (body ids, a < b) that never collide: touching in the zero pose. Filled by physics.
    std::vector<std::pair<int, int>> excluded_link_pairs;
    // Every robot link pair (body ids, a < b) that never collides: the excluded pairs and the pairs on the two
    // sides of one moving joint. Filled by physics.
    std::vector<std::pair<int, int>> never_colliding_link_pairs;
    // Robot links (body ids) that touch the floor in the zero pose: wheels and casters, the robot's support.
    std::vector<int> support_links;
    size_t state_size = 0;             // filled by physics
    CarriedLinks carried;              // links on fixed joints and what their carriers weigh, from the URDF
    std::vector<int> scheduled_body_ids;  // scene elements with a schedule, ascending
    double longest_schedule_period = 0.0;  // s; 0 without schedules
    bool has_schedules() const { return !scheduled_body_ids.empty(); }

    int robot_body_id(int link_index) const { return link_index + 1; }
    // A support link on a floor element (body ids, a < b): the robot standing, not touching the scene.
    bool is_support_contact(int a, int b) const {
        if (b < 1 || b > static_cast<int>(bodies.size()) || bodies[b - 1].kind != SCP_BODY_STATIC) return false;
        return scene.elements[bodies[b - 1].index].category == SceneCategory::Floor &&
               std::find(support_links.begin(), support_links.end(), a) != support_links.end();
    }
    int element_body_id(int element_index) const { return static_cast<int>(robot.links.size()) + element_index + 1; }
};

// Loads and validates everything but the physics-derived fields (finish_model_physics, physics/world.h).
Model load_model(const ModelOptions& options);

}  // namespace scp
