// Scene JSON -> SceneDesc with strict validation: unknown fields are errors (typos should not pass silently),
// and every message names the file and the JSON path of the bad field.
#include "model/scene_loader.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <set>

#include "common/error.h"
#include "model/file_text.h"
#include "model/mesh_loader.h"
#include "model/texture_loader.h"

namespace scp {
namespace {

using nlohmann::json;

constexpr const char* kSchema = "scpcore-scene/1";
constexpr double kDegree = M_PI / 180.0;

class Validator {
public:
    explicit Validator(std::string path) : path_(std::move(path)) {}

    [[noreturn]] void error(const std::string& field, const std::string& message) const {
        fail(SCP_ERR_PARSE, path_ + ": " + field + ": " + message);
    }

    void only_fields(const json& object, const std::string& field, const std::set<std::string>& allowed) const {
        if (!object.is_object()) error(field, "expected an object");
        for (const auto& item : object.items()) {
            if (!allowed.count(item.key())) {
                std::string list;
                for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
                error(field, "unknown field '" + item.key() + "' (expected one of: " + list + ")");
            }
        }
    }

    double number(const json& value, const std::string& field) const {
        if (!value.is_number()) error(field, "expected a number, got " + value.dump());
        const double result = value.get<double>();
        if (!std::isfinite(result)) error(field, "expected a finite number");
        return result;
    }

    double positive(const json& value, const std::string& field) const {
        const double result = number(value, field);
        if (!(result > 0.0)) error(field, "expected a positive number, got " + value.dump());
        return result;
    }

    std::string text(const json& value, const std::string& field) const {
        if (!value.is_string() || value.get<std::string>().empty()) error(field, "expected a non-empty string");
        return value.get<std::string>();
    }

    template <int N>
    Eigen::Matrix<double, N, 1> vector(const json& value, const std::string& field) const {
        if (!value.is_array() || value.size() != N)
            error(field, "expected " + std::to_string(N) + " numbers, got " + value.dump());
        Eigen::Matrix<double, N, 1> result;
        for (int i = 0; i < N; ++i) result[i] = number(value[i], field + "[" + std::to_string(i) + "]");
        return result;
    }

    Colour colour(const json& value, const std::string& field) const {
        const Eigen::Vector3d rgb = vector<3>(value, field);
        if (rgb.minCoeff() < 0.0 || rgb.maxCoeff() > 1.0) error(field, "colour components must lie in [0, 1]");
        return {static_cast<float>(rgb[0]), static_cast<float>(rgb[1]), static_cast<float>(rgb[2])};
    }

private:
    std::string path_;
};

Eigen::Matrix3d rotation_rpy(const Eigen::Vector3d& rpy) {
    return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
}

// What a part takes from its element where it says nothing itself, and where its files are.
struct PartContext {
    Colour colour{0.7f, 0.7f, 0.7f};
    std::shared_ptr<const Texture> texture;
    double texture_size = 1.0;
    std::filesystem::path folder;  // the scene file's: relative mesh and texture paths start there
    TextureCache* textures = nullptr;
};

std::string scene_relative(const std::filesystem::path& folder, const std::string& file) {
    const std::filesystem::path given(file);
    return (given.is_absolute() ? given : folder / given).lexically_normal().string();
}

// A part's or an element's "texture" (an image file) and "texture_size" (m per image), over the fallback's.
void read_texture(const Validator& check, const json& item, const std::string& field, const PartContext& context,
                  std::shared_ptr<const Texture>& texture, double& texture_size) {
    texture = context.texture;
    texture_size = context.texture_size;
    if (item.contains("texture")) {
        const std::string file = check.text(item["texture"], field + ".texture");
        try {
            texture = context.textures->get(scene_relative(context.folder, file));
        } catch (const Error& error) {
            check.error(field + ".texture", error.what());
        }
    }
    if (item.contains("texture_size")) texture_size = check.positive(item["texture_size"], field + ".texture_size");
}

Shape read_part(const Validator& check, const json& part, const std::string& field, const PartContext& context) {
    check.only_fields(part, field, {"shape", "size", "radius", "length", "offset", "rpy_deg", "colour", "file", "scale",
                                    "texture", "texture_size"});
    if (!part.contains("shape")) check.error(field, "missing field 'shape' (box, cylinder, sphere or mesh)");
    Shape shape;
    const std::string kind = check.text(part["shape"], field + ".shape");
    if (kind != "mesh" && (part.contains("file") || part.contains("scale")))
        check.error(field, "'file' and 'scale' are for a mesh part");
    if (kind == "box") {
        shape.type = ShapeType::Box;
        if (!part.contains("size")) check.error(field, "a box needs 'size': [x, y, z] full extents in m");
        shape.size = check.vector<3>(part["size"], field + ".size");
        if (!(shape.size.minCoeff() > 0.0)) check.error(field + ".size", "extents must be positive");
    } else if (kind == "cylinder" || kind == "sphere") {
        shape.type = kind == "cylinder" ? ShapeType::Cylinder : ShapeType::Sphere;
        if (!part.contains("radius")) check.error(field, "a " + kind + " needs 'radius' in m");
        shape.radius = check.positive(part["radius"], field + ".radius");
        if (kind == "cylinder") {
            if (!part.contains("length")) check.error(field, "a cylinder needs 'length' in m");
            shape.length = check.positive(part["length"], field + ".length");
        }
    } else if (kind == "mesh") {
        shape.type = ShapeType::Mesh;
        if (!part.contains("file")) check.error(field, "a mesh needs 'file': a mesh file Assimp reads (OBJ, STL, DAE, ...)");
        Eigen::Vector3d scale = Eigen::Vector3d::Ones();
        if (part.contains("scale")) scale = check.vector<3>(part["scale"], field + ".scale");
        if (!(scale.minCoeff() > 0.0)) check.error(field + ".scale", "factors must be positive");
        try {
            shape.mesh = load_mesh(scene_relative(context.folder, check.text(part["file"], field + ".file")), scale);
        } catch (const Error& error) {
            check.error(field + ".file", error.what());
        }
    } else {
        check.error(field + ".shape", "expected box, cylinder, sphere or mesh, got '" + kind + "'");
    }
    if (part.contains("offset")) shape.origin.translation() = check.vector<3>(part["offset"], field + ".offset");
    if (part.contains("rpy_deg"))
        shape.origin.linear() = rotation_rpy(check.vector<3>(part["rpy_deg"], field + ".rpy_deg") * kDegree);
    shape.colour = part.contains("colour") ? check.colour(part["colour"], field + ".colour") : context.colour;
    read_texture(check, part, field, context, shape.texture, shape.texture_size);
    return shape;
}

SceneCategory read_category(const Validator& check, const json& value, const std::string& field) {
    const std::string name = check.text(value, field);
    if (name == "floor") return SceneCategory::Floor;
    if (name == "wall") return SceneCategory::Wall;
    if (name == "furniture") return SceneCategory::Furniture;
    if (name == "fixture") return SceneCategory::Fixture;
    if (name == "object") return SceneCategory::Object;
    check.error(field, "expected floor, wall, furniture, fixture or object, got '" + name + "'");
}

// Bounds that keep a schedule physical: a slide or swing beyond them would throw the robot about rather than
// distract its camera, and a period far beyond any episode would never change within one.
constexpr double kMaxSlideAmplitude = 2.0;    // m
constexpr double kMaxSwingAmplitude = 180.0;  // deg
constexpr double kMaxPeriod = 1e6;            // s

Schedule read_schedule(const Validator& check, const json& value, const std::string& field) {
    if (!value.is_object()) check.error(field, "expected an object with 'kind' (colour, slide or swing)");
    if (!value.contains("kind")) check.error(field, "missing field 'kind' (colour, slide or swing)");
    const std::string kind = check.text(value["kind"], field + ".kind");
    Schedule schedule;
    std::set<std::string> required = {"kind", "period_s"};
    std::set<std::string> allowed = {"kind", "period_s", "phase"};
    if (kind == "colour") {
        schedule.kind = ScheduleKind::Recolour;
        required.insert("colour");
        allowed.insert("colour");
    } else if (kind == "slide") {
        schedule.kind = ScheduleKind::Slide;
        required.insert({"axis", "amplitude_m"});
        allowed.insert({"axis", "amplitude_m"});
    } else if (kind == "swing") {
        schedule.kind = ScheduleKind::Swing;
        required.insert({"axis", "amplitude_deg"});
        allowed.insert({"axis", "amplitude_deg", "pivot"});
    } else {
        check.error(field + ".kind", "expected colour, slide or swing, got '" + kind + "'");
    }
    check.only_fields(value, field + " (kind " + kind + ")", allowed);
    for (const std::string& key : required)
        if (!value.contains(key)) check.error(field, "a " + kind + " schedule needs '" + key + "'");

    schedule.period = check.positive(value["period_s"], field + ".period_s");
    if (schedule.period > kMaxPeriod)
        check.error(field + ".period_s", "expected at most " + std::to_string(kMaxPeriod) + " s, got " +
                                             value["period_s"].dump());
    if (value.contains("phase")) schedule.phase = check.number(value["phase"], field + ".phase");
    if (schedule.kind == ScheduleKind::Recolour) {
        schedule.colour = check.colour(value["colour"], field + ".colour");
        return schedule;
    }
    const Eigen::Vector3d axis = check.vector<3>(value["axis"], field + ".axis");
    if (!(axis.norm() > 1e-9))
        check.error(field + ".axis", "expected a non-zero direction, got " + value["axis"].dump());
    schedule.axis = axis.normalized();
    if (schedule.kind == ScheduleKind::Slide) {
        schedule.amplitude = check.positive(value["amplitude_m"], field + ".amplitude_m");
        if (schedule.amplitude > kMaxSlideAmplitude)
            check.error(field + ".amplitude_m", "expected a number in (0, 2] m, got " + value["amplitude_m"].dump());
    } else {
        const double degrees = check.positive(value["amplitude_deg"], field + ".amplitude_deg");
        if (degrees > kMaxSwingAmplitude)
            check.error(field + ".amplitude_deg", "expected a number in (0, 180] degrees, got " +
                                                      value["amplitude_deg"].dump());
        schedule.amplitude = degrees * kDegree;
        if (value.contains("pivot")) schedule.pivot = check.vector<3>(value["pivot"], field + ".pivot");
    }
    return schedule;
}

}  // namespace

SceneDesc load_scene(const std::string& path) {
    const std::string text = read_text_file(path, "scene");
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& error) {
        size_t line = 1, column = 1;
        for (size_t i = 0; i + 1 < error.byte && i < text.size(); ++i) {
            if (text[i] == '\n') {
                ++line;
                column = 1;
            } else {
                ++column;
            }
        }
        fail(SCP_ERR_PARSE, path + ":" + std::to_string(line) + ":" + std::to_string(column) +
                                ": malformed JSON: " + error.what());
    }

    const Validator check(path);
    check.only_fields(root, "(top level)", {"schema", "name", "description", "rooms", "elements"});
    if (!root.contains("schema") || root["schema"] != kSchema)
        check.error("schema", std::string("expected \"") + kSchema + "\"");
    SceneDesc scene;
    scene.source_path = path;
    const std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(path)).parent_path();
    TextureCache textures;
    scene.name = root.contains("name") ? check.text(root["name"], "name") : path;

    if (root.contains("rooms")) {
        if (!root["rooms"].is_array()) check.error("rooms", "expected an array");
        for (size_t i = 0; i < root["rooms"].size(); ++i) {
            const std::string field = "rooms[" + std::to_string(i) + "]";
            const json& item = root["rooms"][i];
            check.only_fields(item, field, {"name", "min", "max"});
            for (const char* key : {"name", "min", "max"})
                if (!item.contains(key)) check.error(field, std::string("missing field '") + key + "'");
            Room room;
            room.name = check.text(item["name"], field + ".name");
            room.min = check.vector<2>(item["min"], field + ".min");
            room.max = check.vector<2>(item["max"], field + ".max");
            if (!(room.min.array() < room.max.array()).all()) check.error(field, "min must be below max");
            scene.rooms.push_back(room);
        }
    }

    if (!root.contains("elements") || !root["elements"].is_array()) check.error("elements", "expected an array");
    std::set<std::string> names;
    for (size_t i = 0; i < root["elements"].size(); ++i) {
        const std::string field = "elements[" + std::to_string(i) + "]";
        const json& item = root["elements"][i];
        check.only_fields(item, field, {"name", "category", "pos", "yaw_deg", "mass", "friction", "colour", "texture",
                                        "texture_size", "parts", "schedule"});
        for (const char* key : {"name", "category", "pos", "parts"})
            if (!item.contains(key)) check.error(field, std::string("missing field '") + key + "'");
        SceneElement element;
        element.name = check.text(item["name"], field + ".name");
        if (!names.insert(element.name).second) check.error(field + ".name", "duplicate name '" + element.name + "'");
        element.category = read_category(check, item["category"], field + ".category");
        element.pose.translation() = check.vector<3>(item["pos"], field + ".pos");
        if (item.contains("yaw_deg"))
            element.pose.linear() =
                Eigen::AngleAxisd(check.number(item["yaw_deg"], field + ".yaw_deg") * kDegree, Eigen::Vector3d::UnitZ())
                    .toRotationMatrix();
        if (element.movable()) {
            if (!item.contains("mass")) check.error(field, "an object needs 'mass' in kg");
            element.mass = check.positive(item["mass"], field + ".mass");
        } else if (item.contains("mass")) {
            check.error(field + ".mass", "only category 'object' has a mass (static elements do not move)");
        }
        if (item.contains("friction")) {
            element.friction = check.number(item["friction"], field + ".friction");
            if (element.friction < 0.0) check.error(field + ".friction", "expected >= 0");
        }
        PartContext context;
        context.folder = folder;
        context.textures = &textures;
        if (item.contains("colour")) context.colour = check.colour(item["colour"], field + ".colour");
        read_texture(check, item, field, context, context.texture, context.texture_size);
        const json& parts = item["parts"];
        if (!parts.is_array() || parts.empty()) check.error(field + ".parts", "expected a non-empty array");
        for (size_t p = 0; p < parts.size(); ++p)
            element.parts.push_back(read_part(check, parts[p], field + ".parts[" + std::to_string(p) + "]", context));
        if (item.contains("schedule")) {
            // Only what stays put by ground truth may change on its own: a scheduled object would be both
            // driven and free, and floors and walls bound the rooms the sampler places the robot in.
            if (element.category != SceneCategory::Furniture && element.category != SceneCategory::Fixture)
                check.error(field + ".schedule", "element '" + element.name + "' has category '" +
                                                     item["category"].get<std::string>() +
                                                     "'; only furniture and fixtures may have a schedule");
            element.schedule = read_schedule(check, item["schedule"], field + " ('" + element.name + "').schedule");
        }
        scene.elements.push_back(std::move(element));
    }
    return scene;
}

}  // namespace scp
