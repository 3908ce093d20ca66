// Helpers shared by the C++ unit tests: asset paths, temporary files and a tiny inline scene.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <fstream>
#include <memory>
#include <string>
#include <unistd.h>

#include "common/error.h"
#include "model/model.h"
#include "physics/world.h"

namespace scp::testing {

inline std::string asset(const std::string& relative) { return std::string(SCPCORE_ASSETS) + "/" + relative; }

class TempFile {
public:
    TempFile(const std::string& suffix, const std::string& contents) {
        char pattern[] = "/tmp/scpcore_test_XXXXXX";
        const int fd = mkstemp(pattern);
        close(fd);
        std::remove(pattern);
        path_ = std::string(pattern) + suffix;
        std::ofstream(path_) << contents;
    }
    ~TempFile() { std::remove(path_.c_str()); }
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// A floor, a table in front of the robot's zero pose and a box beside the arm's sweep (+y side), so a
// positive shoulder pan pushes the box.
inline std::string table_scene_json() {
    return R"({"schema": "scpcore-scene/1", "name": "table test",
  "rooms": [{"name": "room", "min": [-3, -3], "max": [3, 3]}],
  "elements": [
    {"name": "floor", "category": "floor", "pos": [0, 0, 0], "parts": [{"shape": "box", "size": [6, 6, 0.1], "offset": [0, 0, -0.05]}]},
    {"name": "table", "category": "furniture", "pos": [0.9, 0, 0], "colour": [0.6, 0.4, 0.2],
     "parts": [{"shape": "box", "size": [0.6, 1.2, 0.04], "offset": [0, 0, 0.63]},
               {"shape": "box", "size": [0.05, 0.05, 0.61], "offset": [0.25, 0.55, 0.305]},
               {"shape": "box", "size": [0.05, 0.05, 0.61], "offset": [-0.25, 0.55, 0.305]},
               {"shape": "box", "size": [0.05, 0.05, 0.61], "offset": [0.25, -0.55, 0.305]},
               {"shape": "box", "size": [0.05, 0.05, 0.61], "offset": [-0.25, -0.55, 0.305]}]},
    {"name": "box", "category": "object", "mass": 0.5, "pos": [0.85, 0.35, 0.75], "colour": [0.9, 0.1, 0.1],
     "parts": [{"shape": "box", "size": [0.1, 0.1, 0.2]}]},
    {"name": "cup", "category": "object", "mass": 0.3, "pos": [1.05, -0.4, 0.7], "colour": [0.1, 0.3, 0.9],
     "parts": [{"shape": "cylinder", "radius": 0.04, "length": 0.1}]}
  ]})";
}

// A pendulum on a fixed stand: a 1 kg bob 0.5 m below a hinge about y (inertia 0.01 kg m^2 about its centre), no
// collision shapes. Its drive is there because a robot needs one, with an effort (1e-9 N m) that cannot matter.
inline const char* const kPendulumUrdf = R"(<robot name="pendulum">
  <link name="world"/>
  <link name="stand"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="weld" type="fixed"><parent link="world"/><child link="stand"/><origin xyz="0 0 2"/></joint>
  <link name="bob"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hinge" type="continuous"><parent link="stand"/><child link="bob"/><axis xyz="0 1 0"/><limit effort="1e-9" velocity="10"/></joint>
</robot>
)";

inline std::shared_ptr<const Model> make_model(const std::string& urdf, const std::string& scene,
                                               ModelOptions options = ModelOptions()) {
    options.set_text(&scp_model_options::robot_path, urdf);
    options.set_text(&scp_model_options::scene_path, scene);
    auto model = std::make_shared<Model>(load_model(options));
    finish_model_physics(*model);
    return model;
}

inline int dof(const Model& model, const std::string& name) {
    for (size_t d = 0; d < model.dof_joints.size(); ++d)
        if (model.robot.joints[model.dof_joints[d]].name == name) return static_cast<int>(d);
    ADD_FAILURE() << "no DOF " << name;
    return 0;
}

inline int body(const Model& model, const std::string& name) {
    for (size_t b = 0; b < model.bodies.size(); ++b)
        if (model.bodies[b].name == name) return static_cast<int>(b) + 1;
    ADD_FAILURE() << "no body " << name;
    return 0;
}

// Plays `count` actions of value `value` on one DOF (all others 0).
inline void play(World& world, int dof_index, double value, int count) {
    std::vector<double> actions(world.model().dof_joints.size(), 0.0);
    actions[dof_index] = value;
    for (int i = 0; i < count; ++i) world.step(actions.data(), actions.size());
}

// Bytes before a state's payload of doubles (magic, version, fingerprint, size, checksum: world_state.cpp).
constexpr size_t kStateHeaderBytes = 32;

inline std::vector<uint8_t> state_of(World& world) {
    std::vector<uint8_t> state(world.state_size());
    world.get_state(state.data(), state.size());
    return state;
}

inline std::string error_message(const std::function<void()>& body) {
    try {
        body();
    } catch (const Error& error) {
        return error.what();
    }
    return "";
}

}  // namespace scp::testing
