// Model loading: the robot loader by extension, URDF and scene parsing, DOF selection, and the messages bad
// files get.
#include <functional>

#include "model/robot_loaders.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

TEST(Model, FetchHasTheTenActuatedDofsInPaperOrder) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    const std::vector<std::string> expected = {"r_wheel_joint",      "l_wheel_joint",       "torso_lift_joint",
                                               "shoulder_pan_joint", "shoulder_lift_joint", "upperarm_roll_joint",
                                               "elbow_flex_joint",   "forearm_roll_joint",  "wrist_flex_joint",
                                               "wrist_roll_joint"};
    ASSERT_EQ(model->dof_joints.size(), expected.size());
    for (size_t d = 0; d < expected.size(); ++d) EXPECT_EQ(model->robot.joints[model->dof_joints[d]].name, expected[d]);
    const RobotJoint& torso = model->robot.joints[model->dof_joints[2]];
    EXPECT_EQ(torso.type, JointType::Prismatic);
    EXPECT_DOUBLE_EQ(torso.upper, 0.38615);
    EXPECT_DOUBLE_EQ(torso.max_velocity, 0.1);
}

TEST(Model, EveryUrdfLinkIsABodyWithItsName) {
    auto model = make_model(asset("robots/fetch.urdf"), "");
    std::vector<std::string> names;
    for (const RobotLink& link : model->robot.links) names.push_back(link.name);
    for (const char* name : {"base_link", "torso_lift_link", "head_tilt_link", "eyes", "gripper_link",
                             "l_gripper_finger_link", "fl_caster_link"})
        EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
    EXPECT_EQ(model->bodies[model->camera_body_id - 1].name, "eyes");
    EXPECT_EQ(model->robot.root_link, 0);
    EXPECT_FALSE(model->robot.fixed_base);
}

TEST(Model, ApartmentHasRoomsFurnitureAndMovableObjects) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    int furniture = 0, walls = 0;
    for (const SceneElement& element : model->scene.elements) {
        furniture += element.category == SceneCategory::Furniture;
        walls += element.category == SceneCategory::Wall;
        if (element.movable()) {
            EXPECT_GT(element.mass, 0.0) << element.name;
        }
    }
    EXPECT_GE(model->scene.rooms.size(), 3u);
    EXPECT_GE(furniture, 10);
    EXPECT_GE(walls, 4);
    EXPECT_GE(model->object_elements.size(), 20u);
}

TEST(Model, TheRobotLoaderIsChosenByTheFilesExtension) {
    ASSERT_GE(robot_loader_count(), 1);
    EXPECT_STREQ(robot_loader_at(0)->extension, ".urdf");
    EXPECT_EQ(robot_loader_at(robot_loader_count()), nullptr);
    EXPECT_EQ(&robot_loader_for("/robots/fetch.urdf"), robot_loader_at(0));
    TempFile urdf_text(".unknown_format", "<robot name=\"r\"/>\n");
    try {
        make_model(urdf_text.path(), "");
        FAIL() << "a robot file of unknown extension was loaded";
    } catch (const Error& error) {
        EXPECT_EQ(error.status(), SCP_ERR_INVALID_ARGUMENT);
        const std::string message = error.what();
        EXPECT_NE(message.find(urdf_text.path()), std::string::npos) << message;
        EXPECT_NE(message.find("(known: .urdf"), std::string::npos) << message;
    }
}

TEST(Model, MalformedUrdfNamesFileAndLine) {
    TempFile urdf(".urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n");
    const std::string message = error_message([&] { make_model(urdf.path(), ""); });
    EXPECT_NE(message.find(urdf.path() + ":"), std::string::npos) << message;
    EXPECT_NE(message.find("malformed XML"), std::string::npos) << message;
}

TEST(Model, UrdfSemanticErrorPointsAtTheJointLine) {
    TempFile urdf(".urdf", "<robot name=\"r\">\n"
                           "  <link name=\"a\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
                           "  <link name=\"b\"/>\n"
                           "  <joint name=\"j\" type=\"revolute\"><parent link=\"a\"/><child link=\"missing\"/></joint>\n"
                           "</robot>\n");
    const std::string message = error_message([&] { make_model(urdf.path(), ""); });
    EXPECT_NE(message.find(urdf.path() + ":4"), std::string::npos) << message;
}

// urdfdom accepts a loop that leaves another link the root (and leaks its links); these must be parse errors.
TEST(Model, JointsThatAreNotATreeAreRejectedAtTheJointLine) {
    const std::string link = "<inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" "
                             "iyz=\"0\"/></inertial>";
    auto robot = [&](const std::string& joints) {
        return "<robot name=\"r\">\n  <link name=\"a\">" + link + "</link>\n  <link name=\"b\">" + link +
               "</link>\n  <link name=\"c\">" + link + "</link>\n" + joints + "</robot>\n";
    };
    const std::string fixed = "type=\"fixed\"><parent link=\"";
    const struct {
        std::string joints, expected;
    } cases[] = {
        {"  <joint name=\"j\" " + fixed + "a\"/><child link=\"b\"/></joint>\n  <joint name=\"k\" " + fixed +
             "c\"/><child link=\"c\"/></joint>\n",
         ":6: joint 'k' connects link 'c' to itself"},
        {"  <joint name=\"j\" " + fixed + "c\"/><child link=\"b\"/></joint>\n  <joint name=\"k\" " + fixed +
             "b\"/><child link=\"c\"/></joint>\n",
         "form a loop"},
        {"  <joint name=\"j\" " + fixed + "a\"/><child link=\"b\"/></joint>\n  <joint name=\"k\" " + fixed +
             "c\"/><child link=\"b\"/></joint>\n",
         ":6: link 'b' is the child of joint 'k' and of joint 'j' (line 5)"},
    };
    for (const auto& test : cases) {
        TempFile urdf(".urdf", robot(test.joints));
        const std::string message = error_message([&] { make_model(urdf.path(), ""); });
        EXPECT_NE(message.find(test.expected), std::string::npos) << message;
    }
}

TEST(Model, UnknownDofListsTheValidNames) {
    ModelOptions options;
    options.dofs = "elbow_flex_joint,no_such_joint";
    const std::string message = error_message([&] { make_model(asset("robots/fetch.urdf"), "", options); });
    EXPECT_NE(message.find("unknown DOF 'no_such_joint'"), std::string::npos) << message;
    EXPECT_NE(message.find("shoulder_pan_joint"), std::string::npos) << message;
}

TEST(Model, DofSubsetKeepsTheGivenOrder) {
    ModelOptions options;
    options.dofs = "wrist_roll_joint, r_wheel_joint";
    auto model = make_model(asset("robots/fetch.urdf"), "", options);
    ASSERT_EQ(model->dof_joints.size(), 2u);
    EXPECT_EQ(model->robot.joints[model->dof_joints[0]].name, "wrist_roll_joint");
}

TEST(ModelOptions, ACopyKeepsItsTextsWhenTheOriginalAndItsStringsAreGone) {
    ModelOptions copy;
    {
        std::string robot = asset("robots/fetch.urdf");
        ModelOptions original;
        original.robot_path = robot.c_str();
        original.dofs = nullptr;
        copy = ModelOptions(original);
        robot.assign(robot.size(), 'x');  // the caller's buffer changes, then goes
    }
    EXPECT_EQ(ModelOptions::text(copy.robot_path), asset("robots/fetch.urdf"));
    EXPECT_EQ(copy.dofs, nullptr);  // NULL stays NULL: "every DOF"
    EXPECT_STREQ(copy.camera_link, "eyes");
    const ModelOptions second = copy;
    EXPECT_NE(second.robot_path, copy.robot_path);  // each copy owns its own
    EXPECT_EQ(load_model(second).dof_joints.size(), load_model(copy).dof_joints.size());
}

TEST(ModelOptions, DefaultsAreTheTablesAndEveryDefaultPassesTheCheck) {
    scp_model_options defaults;
    fill_model_option_defaults(defaults);
    EXPECT_EQ(defaults.physics_dt, 1.0 / 240.0);
    EXPECT_EQ(defaults.solver_iterations, 50);
    EXPECT_EQ(defaults.contact_stiffness, SCP_CONTACT_STIFFNESS_SOLVER_DEFAULT);
    EXPECT_STREQ(defaults.camera_link, "eyes");
    EXPECT_EQ(defaults.robot_path, nullptr);
    const std::string robot = asset("robots/fetch.urdf");
    defaults.robot_path = robot.c_str();
    EXPECT_NO_THROW(check_model_options(defaults));
    defaults.robot_path = nullptr;
    EXPECT_THROW(check_model_options(defaults), Error);
}

TEST(Model, MissingCameraLinkIsAnError) {
    ModelOptions options;
    options.camera_link = "periscope";
    const std::string message = error_message([&] { make_model(asset("robots/fetch.urdf"), "", options); });
    EXPECT_NE(message.find("camera link 'periscope'"), std::string::npos) << message;
}

TEST(Model, SceneMalformedJsonGivesLineAndColumn) {
    TempFile scene(".json", "{\"schema\": \"scpcore-scene/1\",\n \"elements\": [\n  {\"name\": \"a\",, }\n]}\n");
    const std::string message = error_message([&] { make_model(asset("robots/fetch.urdf"), scene.path()); });
    EXPECT_NE(message.find(scene.path() + ":3:"), std::string::npos) << message;
}

TEST(Model, SceneUnknownFieldIsNamedWithItsPath) {
    TempFile scene(".json", R"({"schema": "scpcore-scene/1", "elements": [
      {"name": "floor", "category": "floor", "pos": [0, 0, 0], "parts": [{"shape": "box", "size": [1, 1, 0.1]}]},
      {"name": "cup", "category": "object", "mass": 0.2, "postion": [0, 0, 1], "pos": [0, 0, 1],
       "parts": [{"shape": "sphere", "radius": 0.1}]}]})");
    const std::string message = error_message([&] { make_model(asset("robots/fetch.urdf"), scene.path()); });
    EXPECT_NE(message.find("elements[1]: unknown field 'postion'"), std::string::npos) << message;
}

TEST(Model, SceneObjectWithoutMassIsRejected) {
    TempFile scene(".json", R"({"schema": "scpcore-scene/1", "elements": [
      {"name": "cup", "category": "object", "pos": [0, 0, 1], "parts": [{"shape": "box", "size": [0.1, 0.1, -1]}]}]})");
    const std::string message = error_message([&] { make_model(asset("robots/fetch.urdf"), scene.path()); });
    EXPECT_NE(message.find("elements[0]"), std::string::npos) << message;
    EXPECT_NE(message.find("mass"), std::string::npos) << message;
}

TEST(Model, SameFilesGiveTheSameFingerprintAndOptionsChangeIt) {
    auto a = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    auto b = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    ModelOptions options;
    options.solver_iterations = 20;
    auto c = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), options);
    EXPECT_EQ(a->fingerprint, b->fingerprint);
    EXPECT_NE(a->fingerprint, c->fingerprint);
}

TEST(Model, ControlScenesKeepTheStaticElementsOrTheFloorAndTheRobotFingerprint) {
    auto full = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    ModelOptions options;
    options.scene_content = SCP_SCENE_STATIC;
    auto statics = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), options);
    options.scene_content = SCP_SCENE_FLOOR;
    auto floor = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), options);
    EXPECT_FALSE(full->object_elements.empty());
    EXPECT_TRUE(statics->object_elements.empty());
    EXPECT_EQ(statics->scene.elements.size(), full->scene.elements.size() - full->object_elements.size());
    ASSERT_FALSE(floor->scene.elements.empty());
    for (const SceneElement& element : floor->scene.elements) EXPECT_EQ(element.category, SceneCategory::Floor);
    EXPECT_EQ(floor->robot.links.size(), full->robot.links.size());
    EXPECT_EQ(full->robot_fingerprint, statics->robot_fingerprint);
    EXPECT_EQ(full->robot_fingerprint, floor->robot_fingerprint);
    EXPECT_NE(full->fingerprint, statics->fingerprint);
    EXPECT_NE(full->fingerprint, floor->fingerprint);
    options = ModelOptions();
    options.action_interface = SCP_ACTIONS_POSITION;
    auto position = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"), options);
    EXPECT_NE(full->robot_fingerprint, position->robot_fingerprint);
}
