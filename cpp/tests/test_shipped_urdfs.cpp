// URDFs as robot packages ship them: what the loader fills in for what a file leaves out (each a warning),
// what it locks or leaves out of the DOFs, and the errors a xacro template and a pinned sampler get.
#include <cmath>

#include "model/shape_geometry.h"
#include "model/urdf_loader.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

// A base (box 0.4 x 0.2 x 0.1, 10 kg) with two wheels; the caller's text goes inside <robot> after them.
std::string base_robot(const std::string& more, const std::string& base_inertia =
                                                    R"(<inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>)") {
    return R"(<robot name="shipped">
  <link name="base"><inertial><origin xyz="0 0 0.1"/><mass value="10"/>)" + base_inertia + R"(</inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.2 0.1"/></geometry></collision></link>
  <link name="wheel"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/>
    </inertial><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="wheel_joint" type="continuous"><parent link="base"/><child link="wheel"/><axis xyz="0 1 0"/>
    <origin xyz="0 0.15 0.05"/></joint>
)" + more + "\n</robot>\n";
}

bool any_warning_contains(const std::vector<std::string>& warnings, const std::string& text) {
    return std::any_of(warnings.begin(), warnings.end(),
                       [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

}  // namespace

TEST(ShippedUrdfs, AContinuousJointWithoutALimitGetsTheDocumentedDefaultsAndAWarning) {
    TempFile urdf(".urdf", base_robot(""));
    const RobotDesc robot = load_urdf(urdf.path());
    const RobotJoint& wheel = robot.joints.at(0);
    EXPECT_EQ(wheel.max_velocity, kDefaultContinuousVelocity);
    EXPECT_EQ(wheel.max_effort, kDefaultContinuousEffort);
    EXPECT_TRUE(any_warning_contains(robot.warnings, ":6: continuous joint 'wheel_joint' has no <limit>; using "
                                                     "velocity 10 rad/s and effort 100 N m"));
}

TEST(ShippedUrdfs, AMassedLinkWithAZeroInertiaGetsTheInertiaOfItsCollisionBoxAboutItsCentreOfMass) {
    TempFile urdf(".urdf", base_robot("", R"(<inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/>)"));
    const RobotDesc robot = load_urdf(urdf.path());
    const RobotLink& base = robot.links.at(0);
    // A solid 0.4 x 0.2 x 0.1 box of 10 kg centred on the centre of mass: m (b^2 + c^2) / 12 and so on.
    std::vector<double> moments = {base.principal_inertia.x(), base.principal_inertia.y(), base.principal_inertia.z()};
    std::sort(moments.begin(), moments.end());
    EXPECT_NEAR(moments[0], 10.0 * (0.04 + 0.01) / 12.0, 1e-12);
    EXPECT_NEAR(moments[1], 10.0 * (0.16 + 0.01) / 12.0, 1e-12);
    EXPECT_NEAR(moments[2], 10.0 * (0.16 + 0.04) / 12.0, 1e-12);
    EXPECT_TRUE(base.inertial_frame.translation().isApprox(Eigen::Vector3d(0, 0, 0.1)));
    EXPECT_TRUE(any_warning_contains(robot.warnings, "link 'base' has mass 10 kg and an inertia that is not positive "
                                                     "definite; using the inertia of its collision shapes"));
}

TEST(ShippedUrdfs, AnOffCentreShapeAddsItsParallelAxisTerm) {
    Shape ball;
    ball.type = ShapeType::Sphere;
    ball.radius = 0.1;
    ball.origin.translation() = Eigen::Vector3d(0.5, 0, 0);
    const Eigen::Matrix3d inertia = shapes_inertia({ball}, 2.0, Eigen::Vector3d::Zero());
    EXPECT_NEAR(inertia(0, 0), 0.4 * 2.0 * 0.01, 1e-12);
    EXPECT_NEAR(inertia(1, 1), 0.4 * 2.0 * 0.01 + 2.0 * 0.25, 1e-12);
    EXPECT_NEAR(inertia(2, 2), 0.4 * 2.0 * 0.01 + 2.0 * 0.25, 1e-12);
}

TEST(ShippedUrdfs, ALockedAndAnUndrivableJointAreSimulatedButNotDofsAndRefusedWhenNamed) {
    const std::string fingers = R"(
  <link name="finger_a"><inertial><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <joint name="finger_a_joint" type="revolute"><parent link="base"/><child link="finger_a"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="0"/></joint>
  <link name="finger_b"><inertial><mass value="0.1"/><inertia ixx="1e-4" iyy="1e-4" izz="1e-4" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <joint name="finger_b_joint" type="revolute"><parent link="base"/><child link="finger_b"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="0"/></joint>
  <link name="eyes"/><joint name="eyes_joint" type="fixed"><parent link="base"/><child link="eyes"/></joint>)";
    TempFile urdf(".urdf", base_robot(fingers));
    auto model = make_model(urdf.path(), "");
    ASSERT_EQ(model->dof_joints.size(), 1u);
    EXPECT_EQ(model->robot.joints[model->dof_joints[0]].name, "wheel_joint");
    EXPECT_TRUE(model->robot.joints[1].has_limits);  // lower == upper locks it, as pybullet reads it
    EXPECT_TRUE(any_warning_contains(model->warnings, "joint 'finger_a_joint' is not a DOF: its <limit> has lower == "
                                                      "upper"));
    EXPECT_TRUE(any_warning_contains(model->warnings, "joint 'finger_b_joint' is not a DOF: its <limit velocity> is 0"));
    try {
        ModelOptions options;
        options.dofs = "wheel_joint,finger_b_joint";
        make_model(urdf.path(), "", options);
        FAIL() << "an undrivable DOF was accepted";
    } catch (const Error& error) {
        EXPECT_NE(std::string(error.what()).find("DOF 'finger_b_joint'"), std::string::npos) << error.what();
        EXPECT_NE(std::string(error.what()).find("cannot be a DOF: its <limit velocity> is 0"), std::string::npos)
            << error.what();
    }
}

TEST(ShippedUrdfs, AJointLimitWithoutBoundsLeavesTheJointUnlimitedAsPybulletDoes) {
    const std::string arm = R"(
  <link name="arm"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <joint name="arm_joint" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit effort="5" velocity="1"/></joint>)";
    TempFile urdf(".urdf", base_robot(arm));
    const RobotDesc robot = load_urdf(urdf.path());
    EXPECT_FALSE(robot.joints.at(1).has_limits);
}

TEST(ShippedUrdfs, AMasslessRootFixedToAMassedLinkIsAMobileBase) {
    const std::string text = R"(<robot name="footprint">
  <link name="base_footprint"/>
  <joint name="footprint_joint" type="fixed"><parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.05"/></joint>
  <link name="base_link"><inertial><mass value="5"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/>
    </inertial><collision><geometry><box size="0.3 0.3 0.1"/></geometry></collision></link>
  <link name="eyes"/><joint name="eyes_joint" type="fixed"><parent link="base_link"/><child link="eyes"/></joint>
  <link name="arm"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/>
    </inertial></link>
  <joint name="arm_joint" type="revolute"><parent link="base_link"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
</robot>
)";
    TempFile urdf(".urdf", text);
    auto model = make_model(urdf.path(), "");
    EXPECT_FALSE(model->robot.fixed_base);
    EXPECT_EQ(model->robot.links[model->robot.root_link].name, "base_footprint");
}

TEST(ShippedUrdfs, AXacroExpressionIsAnErrorAtItsOwnLineThatSaysToRunXacro) {
    const std::string imu = R"xml(
  <link name="imu"/>
  <joint name="imu_joint" type="fixed">
    <origin rpy="$(optenv IMU_RPY 0 0 0)" xyz="0 0 0"/>
    <parent link="base"/><child link="imu"/></joint>)xml";
    TempFile urdf(".urdf", base_robot(imu));
    try {
        load_urdf(urdf.path());
        FAIL() << "a xacro expression was accepted";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find(urdf.path() + ":11: <origin> attribute 'rpy' holds the xacro expression "
                                             "'$(optenv IMU_RPY 0 0 0)'"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("expand it first (xacro "), std::string::npos) << message;
    }
}
