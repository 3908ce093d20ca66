// URDF -> RobotDesc. urdfdom does the parsing and semantic checks; TinyXML (which urdfdom itself uses) gives the
// file order of links and joints and the line numbers that error messages need.
#include "model/urdf_loader.h"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "common/error.h"
#include "model/file_text.h"
#include "model/mesh_loader.h"
#include "model/shape_geometry.h"
#include "model/texture_loader.h"

namespace scp {
namespace {

// console_bridge has one global handler; urdfdom reports its errors only through it.
class CapturingHandler : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
    }
    std::vector<std::string> errors;
};

std::mutex& urdfdom_mutex() {
    static std::mutex mutex;
    return mutex;
}

struct ElementLines {
    int robot_line = 1;
    std::vector<std::pair<std::string, int>> links;   // file order
    std::vector<std::pair<std::string, int>> joints;  // file order
    std::map<std::string, const TiXmlElement*> link_elements;
    std::map<std::string, const TiXmlElement*> joint_elements;
};

std::string where(const std::string& path, int line) { return path + ":" + std::to_string(line); }

std::string number(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

// The line of the first link or joint whose name the message quotes, else the <robot> line.
int line_for_message(const std::string& message, const ElementLines& lines) {
    size_t best_position = std::string::npos;
    int best_line = lines.robot_line;
    auto consider = [&](const std::vector<std::pair<std::string, int>>& named) {
        for (const auto& [name, line] : named) {
            for (const char* quote : {"[", "'", "\"", " "}) {
                const std::string closing = std::string(quote) == "[" ? "]" : quote;
                const size_t position = message.find(std::string(quote) + name + closing);
                if (position != std::string::npos && position < best_position) {
                    best_position = position;
                    best_line = line;
                }
            }
        }
    };
    consider(lines.joints);
    consider(lines.links);
    return best_line;
}

// The link named by a joint's <parent> or <child> (the first such element, as urdfdom reads it); empty if none.
std::string joint_link(const TiXmlElement* joint_element, const char* role) {
    const TiXmlElement* element = joint_element->FirstChildElement(role);
    const char* link = element ? element->Attribute("link") : nullptr;
    return link ? link : "";
}

// Joints must form a tree: no link is its own ancestor and none has two parent joints. Checked before urdfdom
// sees the file, because urdfdom links parents to children by shared pointers, so a loop is both accepted (when
// another link is still the root) and leaked (its links keep each other alive).
void check_joint_tree(const TiXmlElement* robot_element, const std::string& path) {
    struct Edge {
        std::string joint, parent;
        int line;
    };
    std::map<std::string, Edge> parent_of;  // child link -> the joint that carries it
    for (const TiXmlElement* element = robot_element->FirstChildElement("joint"); element;
         element = element->NextSiblingElement("joint")) {
        const char* name = element->Attribute("name");
        const std::string joint = name ? name : "";
        const std::string parent = joint_link(element, "parent");
        const std::string child = joint_link(element, "child");
        if (parent.empty() || child.empty()) continue;  // urdfdom reports the missing link
        if (parent == child)
            fail(SCP_ERR_PARSE, where(path, element->Row()) + ": joint '" + joint + "' connects link '" + parent +
                                    "' to itself; the joints of a URDF form a tree");
        const auto [existing, inserted] = parent_of.emplace(child, Edge{joint, parent, element->Row()});
        if (!inserted)
            fail(SCP_ERR_PARSE, where(path, element->Row()) + ": link '" + child + "' is the child of joint '" +
                                    joint + "' and of joint '" + existing->second.joint + "' (line " +
                                    std::to_string(existing->second.line) +
                                    "); each link has at most one parent joint");
    }
    for (const auto& [start, first_edge] : parent_of) {
        std::string link = first_edge.parent;
        std::string loop = "'" + first_edge.joint + "'";
        for (size_t steps = 0; steps < parent_of.size(); ++steps) {
            if (link == start)
                fail(SCP_ERR_PARSE, where(path, first_edge.line) + ": joints " + loop +
                                        " form a loop; the joints of a URDF form a tree");
            const auto up = parent_of.find(link);
            if (up == parent_of.end()) break;
            loop += ", '" + up->second.joint + "'";
            link = up->second.parent;
        }
    }
}

// A URDF written as a xacro template keeps $(...) or ${...} expressions that only xacro expands; urdfdom would
// report the first one it fails to read as a number, at the line of whatever element it was parsing.
void check_no_xacro_expressions(const TiXmlElement* element, const std::string& path) {
    for (const TiXmlAttribute* attribute = element->FirstAttribute(); attribute; attribute = attribute->Next()) {
        const std::string value = attribute->ValueStr();
        const size_t start = std::min(value.find("$("), value.find("${"));
        if (start == std::string::npos) continue;
        const char* name = element->Attribute("name");
        fail(SCP_ERR_PARSE, where(path, element->Row()) + ": <" + element->ValueStr() +
                                (name ? std::string(" name='") + name + "'" : std::string()) + "> attribute '" +
                                attribute->NameTStr() + "' holds the xacro expression '" + value.substr(start) +
                                "'; this file is a xacro template: expand it first (xacro " + path +
                                " > robot.urdf) and load the result");
    }
    for (const TiXmlElement* child = element->FirstChildElement(); child; child = child->NextSiblingElement())
        check_no_xacro_expressions(child, path);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& pose) {
    Eigen::Isometry3d result = Eigen::Isometry3d::Identity();
    result.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
    Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
    result.linear() = rotation.normalized().toRotationMatrix();
    return result;
}

Shape to_shape(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin, const std::string& path,
               int line, const std::string& link_name) {
    Shape shape;
    shape.origin = to_isometry(origin);
    if (!geometry) fail(SCP_ERR_PARSE, where(path, line) + ": link '" + link_name + "' has a shape without geometry");
    switch (geometry->type) {
        case urdf::Geometry::BOX: {
            const auto& box = static_cast<const urdf::Box&>(*geometry);
            shape.type = ShapeType::Box;
            shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
            if (!(shape.size.minCoeff() > 0.0))
                fail(SCP_ERR_PARSE, where(path, line) + ": link '" + link_name + "': box size must be positive");
            break;
        }
        case urdf::Geometry::CYLINDER: {
            const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
            shape.type = ShapeType::Cylinder;
            shape.radius = cylinder.radius;
            shape.length = cylinder.length;
            if (!(shape.radius > 0.0 && shape.length > 0.0))
                fail(SCP_ERR_PARSE, where(path, line) + ": link '" + link_name +
                                        "': cylinder radius and length must be positive");
            break;
        }
        case urdf::Geometry::SPHERE: {
            const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
            shape.type = ShapeType::Sphere;
            shape.radius = sphere.radius;
            if (!(shape.radius > 0.0))
                fail(SCP_ERR_PARSE, where(path, line) + ": link '" + link_name + "': sphere radius must be positive");
            break;
        }
        case urdf::Geometry::MESH: {
            const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
            shape.type = ShapeType::Mesh;
            const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
            if (!(scale.minCoeff() > 0.0))
                fail(SCP_ERR_PARSE, where(path, line) + ": link '" + link_name + "': mesh scale must be positive");
            try {
                shape.mesh = load_mesh(resolve_mesh_path(mesh.filename, path), scale);
            } catch (const Error& error) {
                fail(error.status(), where(path, line) + ": link '" + link_name + "': mesh '" + mesh.filename +
                                         "': " + error.what());
            }
            break;
        }
    }
    return shape;
}

// Optional Bullet-style <contact><lateral_friction value=".."/>...</contact> inside a <link>.
double read_contact_value(const TiXmlElement* link_element, const char* tag, double fallback) {
    if (!link_element) return fallback;
    const TiXmlElement* contact = link_element->FirstChildElement("contact");
    if (!contact) return fallback;
    const TiXmlElement* element = contact->FirstChildElement(tag);
    double value = fallback;
    if (element && element->QueryDoubleAttribute("value", &value) == TIXML_SUCCESS && value >= 0.0) return value;
    return fallback;
}

bool has_contact_flag(const TiXmlElement* link_element, const char* tag) {
    if (!link_element) return false;
    const TiXmlElement* contact = link_element->FirstChildElement("contact");
    return contact && contact->FirstChildElement(tag);
}

// scpcore's <drive max_acceleration=".."/> inside a <joint>; 0 when absent.
double read_drive_acceleration(const TiXmlElement* joint_element, const std::string& path, const std::string& joint) {
    if (!joint_element) return 0.0;
    const TiXmlElement* drive = joint_element->FirstChildElement("drive");
    if (!drive) return 0.0;
    double value = 0.0;
    if (drive->QueryDoubleAttribute("max_acceleration", &value) != TIXML_SUCCESS || !std::isfinite(value) ||
        !(value > 0.0))
        fail(SCP_ERR_PARSE, where(path, drive->Row()) + ": joint '" + joint +
                                "': <drive max_acceleration> must be a positive number (rad/s^2 or m/s^2)");
    return value;
}

void set_inertial(RobotLink& link, const urdf::InertialSharedPtr& inertial, const std::string& path) {
    if (!inertial) return;
    if (!(inertial->mass >= 0.0) || !std::isfinite(inertial->mass))
        fail(SCP_ERR_PARSE, where(path, link.line) + ": link '" + link.name + "': mass must be >= 0");
    link.mass = inertial->mass;
    Eigen::Matrix3d inertia;
    inertia << inertial->ixx, inertial->ixy, inertial->ixz, inertial->ixy, inertial->iyy, inertial->iyz,
        inertial->ixz, inertial->iyz, inertial->izz;
    // Featherstone links need a diagonal inertia: move the inertial frame onto the principal axes.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
    Eigen::Matrix3d axes = solver.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    link.principal_inertia = solver.eigenvalues();
    link.inertial_frame = to_isometry(inertial->origin);
    link.inertial_frame.linear() = link.inertial_frame.linear() * axes;
    if (!inertia.allFinite())
        fail(SCP_ERR_PARSE, where(path, link.line) + ": link '" + link.name + "': inertia must be finite");
    // Not positive definite (exporters write zeros for marker and sensor links): set_inertia_from_geometry
    // replaces it.
    if (link.mass > 0.0 && !(link.principal_inertia.minCoeff() > 0.0)) link.principal_inertia.setZero();
}

// A link with a mass and an inertia that is not positive definite (all zero, or zero about an axis) gets the
// inertia of its collision shapes (else its visual shapes, else a 1 cm ball) filled with that mass, about the
// URDF's centre of mass: what pybullet computes for every link unless told to use the file's.
void set_inertia_from_geometry(RobotLink& link, const std::string& path, std::vector<std::string>& warnings) {
    if (!(link.mass > 0.0) || !link.principal_inertia.isZero(0.0)) return;
    const Eigen::Vector3d centre = link.inertial_frame.translation();
    std::string source = "collision shapes";
    Eigen::Matrix3d inertia = shapes_inertia(link.collisions, link.mass, centre);
    if (inertia.isZero(0.0)) {
        source = "visual shapes";
        inertia = shapes_inertia(link.visuals, link.mass, centre);
    }
    if (inertia.isZero(0.0) || !(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues().minCoeff() > 0.0)) {
        source = "a ball of 1 cm radius (the link has no shape with volume)";
        inertia = Eigen::Matrix3d::Identity() * (0.4 * link.mass * 1e-4);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
    Eigen::Matrix3d axes = solver.eigenvectors();
    if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
    link.principal_inertia = solver.eigenvalues();
    link.inertial_frame.linear() = axes;
    warnings.push_back(where(path, link.line) + ": link '" + link.name + "' has mass " + number(link.mass) +
                       " kg and an inertia that is not positive definite; using the inertia of its " + source);
}

// pybullet's reading of <limit lower upper>: both bounds absent (or lower > upper) is no limit; lower == upper
// locks the joint there.
bool joint_has_bounds(const TiXmlElement* joint_element) {
    const TiXmlElement* limit = joint_element ? joint_element->FirstChildElement("limit") : nullptr;
    return limit && (limit->Attribute("lower") || limit->Attribute("upper"));
}

}  // namespace

RobotDesc load_urdf(const std::string& path, bool weld_root) {
    const std::string text = read_text_file(path, "URDF");

    TiXmlDocument document;
    document.Parse(text.c_str());
    if (document.Error()) {
        fail(SCP_ERR_PARSE, where(path, document.ErrorRow()) + ": malformed XML: " + document.ErrorDesc());
    }
    const TiXmlElement* robot_element = document.FirstChildElement("robot");
    if (!robot_element) fail(SCP_ERR_PARSE, path + ":1: no <robot> element (is this a URDF file?)");

    ElementLines lines;
    lines.robot_line = robot_element->Row();
    for (const TiXmlElement* element = robot_element->FirstChildElement(); element;
         element = element->NextSiblingElement()) {
        const char* name = element->Attribute("name");
        const std::string tag = element->ValueStr();
        if (tag == "link") {
            lines.links.emplace_back(name ? name : "", element->Row());
            if (name) lines.link_elements[name] = element;
        } else if (tag == "joint") {
            lines.joints.emplace_back(name ? name : "", element->Row());
            if (name) lines.joint_elements[name] = element;
        }
    }

    check_no_xacro_expressions(robot_element, path);
    check_joint_tree(robot_element, path);

    urdf::ModelInterfaceSharedPtr parsed;
    {
        std::lock_guard<std::mutex> lock(urdfdom_mutex());
        CapturingHandler handler;
        console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
        console_bridge::useOutputHandler(&handler);
        try {
            parsed = urdf::parseURDF(text);
        } catch (const std::exception& error) {
            handler.errors.push_back(error.what());
            parsed.reset();
        }
        console_bridge::useOutputHandler(previous);
        if (!parsed) {
            std::string message = handler.errors.empty() ? "urdfdom rejected the file" : handler.errors.front();
            fail(SCP_ERR_PARSE, where(path, line_for_message(message, lines)) + ": invalid URDF: " + message);
        }
    }

    RobotDesc robot;
    robot.fixed_base = weld_root;
    robot.name = parsed->getName();
    robot.source_path = path;

    std::map<std::string, int> link_index;
    for (const auto& [name, line] : lines.links) {
        if (name == "world") continue;  // the fixed-base convention: not a body
        urdf::LinkConstSharedPtr source = parsed->getLink(name);
        if (!source) fail(SCP_ERR_PARSE, where(path, line) + ": link without a usable name");
        RobotLink link;
        link.name = name;
        link.line = line;
        set_inertial(link, source->inertial, path);
        for (const auto& visual : source->visual_array) {
            Shape shape = to_shape(visual->geometry, visual->origin, path, line, name);
            if (visual->material) {
                shape.colour = {visual->material->color.r, visual->material->color.g, visual->material->color.b};
                if (!visual->material->texture_filename.empty()) {
                    const std::string& file = visual->material->texture_filename;
                    try {
                        shape.texture = load_texture(resolve_mesh_path(file, path));
                    } catch (const Error& error) {
                        fail(error.status(), where(path, line) + ": link '" + name + "': texture '" + file + "': " +
                                                 error.what());
                    }
                }
            }
            link.visuals.push_back(shape);
        }
        for (const auto& collision : source->collision_array) {
            link.collisions.push_back(to_shape(collision->geometry, collision->origin, path, line, name));
        }
        set_inertia_from_geometry(link, path, robot.warnings);
        const TiXmlElement* element = lines.link_elements[name];
        link.friction = read_contact_value(element, "lateral_friction", link.friction);
        link.rolling_friction = read_contact_value(element, "rolling_friction", link.rolling_friction);
        link.spinning_friction = read_contact_value(element, "spinning_friction", link.spinning_friction);
        link.friction_anchor = has_contact_flag(element, "friction_anchor");
        link.contact_stiffness = read_contact_value(element, "stiffness", 0.0);
        link.contact_damping = read_contact_value(element, "damping", 0.0);
        if ((link.contact_stiffness > 0.0) != (link.contact_damping > 0.0))
            fail(SCP_ERR_PARSE, where(path, line) + ": link '" + name +
                                    "': <contact> needs both <stiffness> and <damping> (positive) or neither");
        link_index[name] = static_cast<int>(robot.links.size());
        robot.links.push_back(std::move(link));
    }

    for (const auto& [name, line] : lines.joints) {
        urdf::JointConstSharedPtr source = parsed->getJoint(name);
        if (!source) fail(SCP_ERR_PARSE, where(path, line) + ": joint without a usable name");
        if (source->parent_link_name == "world") {
            if (source->type != urdf::Joint::FIXED)
                fail(SCP_ERR_PARSE, where(path, line) + ": joint '" + name +
                                        "' attaches to 'world'; only a fixed joint may do that");
            robot.fixed_base = true;
            robot.world_joint = true;
            robot.fixed_base_origin = to_isometry(source->parent_to_joint_origin_transform);
            continue;
        }
        if (source->child_link_name == "world")
            fail(SCP_ERR_PARSE, where(path, line) + ": joint '" + name +
                                    "' has 'world' as its child; 'world' can only be a parent");
        RobotJoint joint;
        joint.name = name;
        joint.line = line;
        switch (source->type) {
            case urdf::Joint::FIXED: joint.type = JointType::Fixed; break;
            case urdf::Joint::REVOLUTE: joint.type = JointType::Revolute; break;
            case urdf::Joint::CONTINUOUS: joint.type = JointType::Continuous; break;
            case urdf::Joint::PRISMATIC: joint.type = JointType::Prismatic; break;
            default:
                fail(SCP_ERR_PARSE, where(path, line) + ": joint '" + name +
                                        "': floating and planar joints are not supported");
        }
        joint.parent_link = link_index.at(source->parent_link_name);
        joint.child_link = link_index.at(source->child_link_name);
        joint.origin = to_isometry(source->parent_to_joint_origin_transform);
        Eigen::Vector3d axis(source->axis.x, source->axis.y, source->axis.z);
        if (joint.type != JointType::Fixed) {
            if (!(axis.norm() > 1e-9)) fail(SCP_ERR_PARSE, where(path, line) + ": joint '" + name + "': zero axis");
            joint.axis = axis.normalized();
        }
        if (source->limits) {
            joint.lower = source->limits->lower;
            joint.upper = source->limits->upper;
            joint.max_velocity = source->limits->velocity;
            joint.max_effort = source->limits->effort;
            // As pybullet reads it: no bounds or lower > upper is no limit, lower == upper locks the joint.
            joint.has_limits = joint.type != JointType::Continuous && joint_has_bounds(lines.joint_elements[name]) &&
                               joint.lower <= joint.upper;
        } else if (joint.type == JointType::Continuous) {
            // URDF makes <limit> optional for a continuous joint (wheels are often written so).
            joint.max_velocity = kDefaultContinuousVelocity;
            joint.max_effort = kDefaultContinuousEffort;
            robot.warnings.push_back(where(path, line) + ": continuous joint '" + name +
                                     "' has no <limit>; using velocity " + number(kDefaultContinuousVelocity) +
                                     " rad/s and effort " + number(kDefaultContinuousEffort) + " N m");
        }
        joint.max_acceleration = read_drive_acceleration(lines.joint_elements[name], path, name);
        if (joint.max_acceleration > 0.0 && joint.type == JointType::Fixed)
            fail(SCP_ERR_PARSE, where(path, line) + ": joint '" + name + "': a fixed joint has no drive");
        robot.links[joint.child_link].parent_joint = static_cast<int>(robot.joints.size());
        robot.joints.push_back(std::move(joint));
    }

    if (robot.links.empty()) fail(SCP_ERR_PARSE, where(path, lines.robot_line) + ": the robot has no links");
    for (size_t i = 0; i < robot.links.size(); ++i) {
        if (robot.links[i].parent_joint < 0) {
            if (robot.root_link >= 0)
                fail(SCP_ERR_PARSE, where(path, robot.links[i].line) + ": link '" + robot.links[i].name +
                                        "' has no parent joint, but '" + robot.links[robot.root_link].name +
                                        "' is already the root");
            robot.root_link = static_cast<int>(i);
        }
    }
    // Parents before children; children in URDF joint order.
    robot.topological_links.push_back(robot.root_link);
    for (size_t cursor = 0; cursor < robot.topological_links.size(); ++cursor) {
        const int parent = robot.topological_links[cursor];
        for (const RobotJoint& joint : robot.joints)
            if (joint.parent_link == parent) robot.topological_links.push_back(joint.child_link);
    }
    return robot;
}

}  // namespace scp
