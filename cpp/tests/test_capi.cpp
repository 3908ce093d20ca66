// The C boundary: statuses, thread-local messages, NULL handling, nothing thrown across.
#include <cstdio>
#include <thread>

#include "scpcore/scpcore.h"
#include "test_support.h"

using scp::testing::asset;

namespace {

scp_model* fetch_model() {
    scp_model_options options;
    scp_model_options_default(&options);
    const std::string urdf = asset("robots/fetch.urdf");
    options.robot_path = urdf.c_str();
    scp_model* model = nullptr;
    EXPECT_EQ(scp_model_create(&options, &model), SCP_OK) << scp_last_error();
    return model;
}

}  // namespace

TEST(CApi, FreeingNullIsANoOp) {
    scp_model_free(nullptr);
    scp_world_free(nullptr);
    scp_renderer_free(nullptr);
}

TEST(CApi, MissingFilesGiveIoErrorsNamingThePath) {
    scp_model_options options;
    scp_model_options_default(&options);
    options.robot_path = "/nonexistent/robot.urdf";
    scp_model* model = reinterpret_cast<scp_model*>(0x1);
    EXPECT_EQ(scp_model_create(&options, &model), SCP_ERR_IO);
    EXPECT_EQ(model, nullptr);
    EXPECT_NE(std::string(scp_last_error()).find("/nonexistent/robot.urdf"), std::string::npos);
}

TEST(CApi, NullArgumentsAreInvalidArguments) {
    EXPECT_EQ(scp_model_create(nullptr, nullptr), SCP_ERR_INVALID_ARGUMENT);
    scp_model* model = fetch_model();
    EXPECT_EQ(scp_model_get_info(model, nullptr), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(scp_world_create(nullptr, nullptr), SCP_ERR_INVALID_ARGUMENT);
    scp_world* world = nullptr;
    ASSERT_EQ(scp_world_create(model, &world), SCP_OK);
    EXPECT_EQ(scp_world_step(world, nullptr, 10), SCP_ERR_INVALID_ARGUMENT);
    const uint8_t byte = 0;
    EXPECT_EQ(scp_world_set_robot_state(world, nullptr, &byte, 1), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(scp_world_set_robot_state(world, model, nullptr, 0), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(scp_world_set_robot_state(world, model, &byte, 1), SCP_ERR_STATE);
    EXPECT_EQ(scp_model_dof_name(model, 99), nullptr);
    EXPECT_NE(std::string(scp_last_error()).find("dof index 99"), std::string::npos);
    scp_world_free(world);
    scp_model_free(model);
}

TEST(CApi, WorldOutlivesItsFreedModel) {
    scp_model* model = fetch_model();
    scp_world* world = nullptr;
    ASSERT_EQ(scp_world_create(model, &world), SCP_OK);
    scp_model_free(model);
    std::vector<double> actions(10, 0.5);
    EXPECT_EQ(scp_world_step(world, actions.data(), actions.size()), SCP_OK);
    scp_world_free(world);
}

TEST(CApi, ErrorMessagesAreThreadLocal) {
    scp_model* model = fetch_model();
    EXPECT_EQ(scp_model_dof_name(model, -1), nullptr);
    const std::string here = scp_last_error();
    std::string there;
    std::thread([&] {
        int32_t index = 0;
        EXPECT_EQ(scp_model_find_dof(model, "no_joint", &index), SCP_ERR_INVALID_ARGUMENT);
        there = scp_last_error();
    }).join();
    EXPECT_EQ(std::string(scp_last_error()), here);
    EXPECT_NE(there.find("no_joint"), std::string::npos);
    scp_model_free(model);
}

TEST(CApi, RenderChecksBufferSizes) {
    scp_model* model = fetch_model();
    scp_world* world = nullptr;
    ASSERT_EQ(scp_world_create(model, &world), SCP_OK);
    scp_renderer_options options;
    scp_renderer_options_default(&options);
    scp_renderer* renderer = nullptr;
    ASSERT_EQ(scp_renderer_create(model, &options, &renderer), SCP_OK) << scp_last_error();
    std::vector<uint8_t> rgb(128 * 128 * 3);
    EXPECT_EQ(scp_render(renderer, world, rgb.data(), rgb.size() - 1, nullptr, 0), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(scp_render(renderer, world, rgb.data(), rgb.size(), nullptr, 0), SCP_OK);
    scp_renderer_free(renderer);
    scp_world_free(world);
    scp_model_free(model);
}

TEST(CApi, StatusNamesAreTheConstantNames) {
    EXPECT_STREQ(scp_status_name(SCP_ERR_PARSE), "SCP_ERR_PARSE");
    // "MAJOR.MINOR.PATCH", the CMake project's version (what the Python package checks at import).
    EXPECT_STREQ(scp_version(), SCPCORE_VERSION);
    int major = -1, minor = -1, patch = -1;
    char rest = 0;
    EXPECT_EQ(std::sscanf(scp_version(), "%d.%d.%d%c", &major, &minor, &patch, &rest), 3) << scp_version();
}

TEST(CApi, ModelOptionsDefaultToTheWholeSceneAndVelocityActions) {
    scp_model_options options;
    scp_model_options_default(&options);
    EXPECT_EQ(options.scene_content, SCP_SCENE_ALL);
    EXPECT_EQ(options.action_interface, SCP_ACTIONS_VELOCITY);
    const std::string urdf = asset("robots/fetch.urdf");
    options.robot_path = urdf.c_str();
    scp_model* model = nullptr;
    options.scene_content = 3;
    EXPECT_EQ(scp_model_create(&options, &model), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_NE(std::string(scp_last_error()).find("scene_content"), std::string::npos);
    options.scene_content = SCP_SCENE_FLOOR;
    options.action_interface = -1;
    EXPECT_EQ(scp_model_create(&options, &model), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_NE(std::string(scp_last_error()).find("action_interface"), std::string::npos);
    EXPECT_EQ(model, nullptr);
}

TEST(CApi, AnUnknownSolverIsRefusedNamingTheKnownOnes) {
    scp_model_options options;
    scp_model_options_default(&options);
    EXPECT_EQ(options.solver, SCP_SOLVER_SEQUENTIAL_IMPULSE);
    const std::string urdf = asset("robots/fetch.urdf");
    options.robot_path = urdf.c_str();
    scp_model* model = nullptr;
    for (const int32_t unknown : {3, -1}) {
        options.solver = unknown;
        EXPECT_EQ(scp_model_create(&options, &model), SCP_ERR_INVALID_ARGUMENT);
        const std::string message = scp_last_error();
        EXPECT_NE(message.find("options.solver"), std::string::npos) << message;
        EXPECT_NE(message.find("SCP_SOLVER_GENERALIZED (2)"), std::string::npos) << message;
        EXPECT_EQ(model, nullptr);
    }
    options.solver = SCP_SOLVER_GENERALIZED;
    ASSERT_EQ(scp_model_create(&options, &model), SCP_OK) << scp_last_error();
    scp_model_free(model);
}

TEST(CApi, AnUnknownFrictionShapeIsRefusedNamingTheKnownOnes) {
    scp_model_options options;
    scp_model_options_default(&options);
    EXPECT_EQ(options.friction_shape, SCP_FRICTION_SOLVER_DEFAULT);
    const std::string urdf = asset("robots/fetch.urdf");
    options.robot_path = urdf.c_str();
    scp_model* model = nullptr;
    for (const int32_t unknown : {2, -1}) {
        options.friction_shape = unknown;
        EXPECT_EQ(scp_model_create(&options, &model), SCP_ERR_INVALID_ARGUMENT);
        const std::string message = scp_last_error();
        EXPECT_NE(message.find("options.friction_shape"), std::string::npos) << message;
        EXPECT_NE(message.find("SCP_FRICTION_BOX (1)"), std::string::npos) << message;
        EXPECT_EQ(model, nullptr);
    }
    options.friction_shape = SCP_FRICTION_BOX;
    ASSERT_EQ(scp_model_create(&options, &model), SCP_OK) << scp_last_error();
    scp_model_free(model);
}

TEST(CApi, TheSceneSeedDefaultsToTheFilePlacementAndMovesObjectsWhenSet) {
    const std::string urdf = asset("robots/fetch.urdf"), scene = asset("scenes/office.json");
    auto object_poses = [&](uint64_t seed) {
        scp_model_options options;
        scp_model_options_default(&options);
        EXPECT_EQ(options.scene_seed, 0u);
        options.robot_path = urdf.c_str();
        options.scene_path = scene.c_str();
        options.scene_seed = seed;
        scp_model* model = nullptr;
        EXPECT_EQ(scp_model_create(&options, &model), SCP_OK) << scp_last_error();
        scp_world* world = nullptr;
        EXPECT_EQ(scp_world_create(model, &world), SCP_OK);
        scp_model_info info;
        EXPECT_EQ(scp_model_get_info(model, &info), SCP_OK);
        std::vector<double> poses(static_cast<size_t>(info.object_count) * 7);
        EXPECT_EQ(scp_world_get_object_poses(world, poses.data(), poses.size()), SCP_OK);
        scp_world_free(world);
        scp_model_free(model);
        return poses;
    };
    const std::vector<double> file = object_poses(0), moved = object_poses(9), again = object_poses(9);
    EXPECT_EQ(moved, again);
    EXPECT_NE(moved, file);
}

TEST(CApi, BodiesReportTheirSceneTruthMassAndTheLinksEachDofMoves) {
    const std::string urdf = asset("robots/fetch.urdf"), scene = asset("scenes/apartment.json");
    scp_model_options options;
    scp_model_options_default(&options);
    options.robot_path = urdf.c_str();
    options.scene_path = scene.c_str();
    scp_model* model = nullptr;
    ASSERT_EQ(scp_model_create(&options, &model), SCP_OK) << scp_last_error();
    int32_t lamp = 0, armchair = 0, wrist = 0, wheel = 0;
    ASSERT_EQ(scp_model_find_body(model, "bedside_lamp", &lamp), SCP_OK);
    ASSERT_EQ(scp_model_find_body(model, "armchair", &armchair), SCP_OK);
    EXPECT_STREQ(scp_model_body_category(model, lamp), "fixture");
    scp_body_kind kind;
    ASSERT_EQ(scp_model_get_body_kind(model, lamp, &kind), SCP_OK);
    EXPECT_EQ(kind, SCP_BODY_STATIC);
    double mass = -1.0;
    ASSERT_EQ(scp_model_get_body_mass(model, lamp, &mass), SCP_OK);
    EXPECT_EQ(mass, 0.0);
    ASSERT_EQ(scp_model_get_body_mass(model, armchair, &mass), SCP_OK);
    EXPECT_EQ(mass, 30.0);
    EXPECT_EQ(scp_model_get_body_mass(model, 0, &mass), SCP_ERR_INVALID_ARGUMENT);

    scp_model_info info;
    ASSERT_EQ(scp_model_get_info(model, &info), SCP_OK);
    EXPECT_STREQ(scp_model_body_name(model, info.gripper_body_id), "r_gripper_finger_link");
    ASSERT_EQ(scp_model_find_dof(model, "wrist_roll_joint", &wrist), SCP_OK);
    ASSERT_EQ(scp_model_find_dof(model, "r_wheel_joint", &wheel), SCP_OK);
    size_t count = 0;
    ASSERT_EQ(scp_model_get_dof_links(model, wrist, nullptr, 0, &count), SCP_OK);
    std::vector<int32_t> links(count);
    ASSERT_EQ(scp_model_get_dof_links(model, wrist, links.data(), links.size(), &count), SCP_OK);
    std::vector<std::string> names;
    for (int32_t id : links) names.push_back(scp_model_body_name(model, id));
    EXPECT_EQ(names, (std::vector<std::string>{"wrist_roll_link", "gripper_link", "r_gripper_finger_link",
                                               "l_gripper_finger_link"}));
    int32_t wheel_link = 0;
    ASSERT_EQ(scp_model_get_dof_links(model, wheel, &wheel_link, 1, &count), SCP_OK);
    EXPECT_EQ(count, 1u);
    EXPECT_STREQ(scp_model_body_name(model, wheel_link), "r_wheel_link");
    EXPECT_EQ(scp_model_get_dof_links(model, 99, nullptr, 0, &count), SCP_ERR_INVALID_ARGUMENT);
    scp_model_free(model);
}

TEST(CApi, EachTaskSaysHowItsEnvironmentsAreRegistered) {
    scp_task_info info;
    ASSERT_EQ(scp_task_get_info(0, &info), SCP_OK) << scp_last_error();  // reach
    EXPECT_EQ(info.solver, SCP_SOLVER_DIRECT);
    EXPECT_STREQ(info.starts, "reach");
    EXPECT_EQ(info.object_max_distance_m, 0.0);  // the environment options' own default
    EXPECT_STREQ(info.id_name, "");
    EXPECT_EQ(info.id_version, 2);
    ASSERT_EQ(scp_task_get_info(1, &info), SCP_OK) << scp_last_error();  // push, sized as FetchPush is
    EXPECT_EQ(info.solver, SCP_SOLVER_SEQUENTIAL_IMPULSE);
    EXPECT_EQ(info.object_max_distance_m, 0.25);
    EXPECT_EQ(info.goal_range_m[0], 0.10);
    EXPECT_EQ(info.goal_range_m[1], 0.15);
    ASSERT_EQ(scp_task_get_info(3, &info), SCP_OK) << scp_last_error();  // push_clear: push's third id version
    EXPECT_EQ(info.solver, SCP_SOLVER_GENERALIZED);
    EXPECT_STREQ(info.starts, "near_object");
    EXPECT_STREQ(info.id_name, "Push");
    EXPECT_EQ(info.id_version, 3);
    EXPECT_STREQ(info.id_robots, "Fetch");
    EXPECT_EQ(scp_task_get_info(scp_task_count(), &info), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_NE(std::string(scp_last_error()).find("task index"), std::string::npos);
    EXPECT_EQ(scp_task_get_info(0, nullptr), SCP_ERR_INVALID_ARGUMENT);
}

TEST(CApi, EnvOptionsNameTheirTaskFromTheTaskList) {
    ASSERT_GE(scp_task_count(), 2);
    EXPECT_STREQ(scp_task_name(0), "reach");
    EXPECT_STREQ(scp_task_name(1), "push");
    EXPECT_NE(std::string(scp_task_description(1)).find("goal"), std::string::npos);
    EXPECT_EQ(scp_task_name(scp_task_count()), nullptr);
    EXPECT_NE(std::string(scp_last_error()).find("task index " + std::to_string(scp_task_count())), std::string::npos);
    EXPECT_EQ(scp_task_description(-1), nullptr);

    const std::string urdf = asset("robots/fetch.urdf"), scene = asset("scenes/apartment.json");
    scp_model_options model_options;
    scp_model_options_default(&model_options);
    model_options.robot_path = urdf.c_str();
    model_options.scene_path = scene.c_str();
    scp_model* model = nullptr;
    ASSERT_EQ(scp_model_create(&model_options, &model), SCP_OK) << scp_last_error();
    scp_env_options options;
    scp_env_options_default(&options);
    EXPECT_STREQ(options.task, "push");
    options.num_threads = 1;
    scp_env_batch* pool = reinterpret_cast<scp_env_batch*>(0x1);
    options.task = "fly";
    EXPECT_EQ(scp_env_batch_create(model, &options, 1, &pool), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(pool, nullptr);
    EXPECT_NE(std::string(scp_last_error()).find("expected one of reach, push"), std::string::npos)
        << scp_last_error();
    options.task = nullptr;
    EXPECT_EQ(scp_env_batch_create(model, &options, 1, &pool), SCP_ERR_INVALID_ARGUMENT);
    options.task = "reach";
    ASSERT_EQ(scp_env_batch_create(model, &options, 1, &pool), SCP_OK) << scp_last_error();
    scp_env_batch_free(pool);
    scp_model_free(model);
}

TEST(CApi, RobotFormatsListTheExtensionsAModelLoads) {
    ASSERT_GE(scp_robot_format_count(), 1);
    EXPECT_STREQ(scp_robot_format_extension(0), ".urdf");
    EXPECT_EQ(scp_robot_format_extension(scp_robot_format_count()), nullptr);
    EXPECT_NE(std::string(scp_last_error()).find("robot format index"), std::string::npos);
    scp_model_options options;
    scp_model_options_default(&options);
    options.robot_path = "/robots/fetch.unknown_format";
    scp_model* model = reinterpret_cast<scp_model*>(0x1);
    EXPECT_EQ(scp_model_create(&options, &model), SCP_ERR_INVALID_ARGUMENT);
    EXPECT_EQ(model, nullptr);
    EXPECT_NE(std::string(scp_last_error()).find("known: .urdf"), std::string::npos) << scp_last_error();
}
