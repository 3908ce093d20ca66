// Mesh files (Assimp), URDF mesh paths, and the scene randomisation seed.
#include <cstring>

#include "model/mesh_loader.h"
#include "model/scene_randomizer.h"
#include "model/shape_geometry.h"
#include "test_support.h"

using namespace scp;
using namespace scp::testing;

namespace {

// A binary STL of one right triangle (0,0,0) (1,0,0) (0,1,0) and its mirror below, as bytes.
std::string two_triangle_stl() {
    std::string bytes(80, '\0');
    const uint32_t count = 2;
    bytes.append(reinterpret_cast<const char*>(&count), 4);
    const float triangles[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, -1, 0, 0, -1, 0, 1, -1, 1, 0, -1}};
    for (const auto& triangle : triangles) {
        bytes.append(reinterpret_cast<const char*>(triangle), sizeof triangle);
        bytes.append(2, '\0');
    }
    return bytes;
}

}  // namespace

TEST(Meshes, BinaryStlTrianglesAreReadAndScaled) {
    TempFile stl(".stl", two_triangle_stl());
    auto mesh = load_mesh(stl.path(), Eigen::Vector3d(2.0, 3.0, 1.0));
    ASSERT_EQ(mesh->triangles.size(), 2u);
    Eigen::AlignedBox3d bounds;
    for (const Eigen::Vector3d& v : mesh->vertices) bounds.extend(v);
    EXPECT_TRUE(bounds.min().isApprox(Eigen::Vector3d(0, 0, -1)));
    EXPECT_TRUE(bounds.max().isApprox(Eigen::Vector3d(2, 3, 0)));
}

TEST(Meshes, ObjWithQuadsIsTriangulatedAndItsVolumeIsExact) {
    // A unit cube of six quads.
    TempFile obj(".obj",
                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                 "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
    Shape shape;
    shape.type = ShapeType::Mesh;
    shape.mesh = load_mesh(obj.path(), Eigen::Vector3d::Constant(0.5));
    EXPECT_EQ(shape.mesh->triangles.size(), 12u);
    EXPECT_NEAR(part_volume(shape), 0.125, 1e-12);
    const Eigen::AlignedBox3d bounds = shape_bounds(Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0)), shape);
    EXPECT_TRUE(bounds.min().isApprox(Eigen::Vector3d(1, 0, 0)));
    EXPECT_TRUE(bounds.max().isApprox(Eigen::Vector3d(1.5, 0.5, 0.5)));
}

TEST(Meshes, AnObjMaterialGivesItsColourAndAFileWithoutOneNone) {
    TempFile obj(".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    const auto plain = load_mesh(obj.path(), Eigen::Vector3d::Ones());
    EXPECT_FALSE(plain->has_own_colours);
    EXPECT_TRUE(plain->colours.empty());
    ASSERT_EQ(plain->parts.size(), 1u);
    EXPECT_EQ(plain->parts[0].texture, -1);
    // The material file sits beside the mesh (both temporary files share a folder), named by mtllib.
    TempFile mtl(".mtl", "newmtl leaf\nKd 0.1 0.8 0.2\n");
    const std::string mtl_name = mtl.path().substr(mtl.path().find_last_of('/') + 1);
    TempFile coloured(".obj", "mtllib " + mtl_name + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl leaf\nf 1 2 3\n");
    const auto leaf = load_mesh(coloured.path(), Eigen::Vector3d::Ones());
    EXPECT_TRUE(leaf->has_own_colours);
    ASSERT_EQ(leaf->colours.size(), leaf->vertices.size());
    EXPECT_FLOAT_EQ(leaf->colours[0][1], 0.8f);
}

TEST(Meshes, UnreadableAndMissingFilesGetTypedErrors) {
    TempFile junk(".stl", "not a mesh at all");
    try {
        load_mesh(junk.path(), Eigen::Vector3d::Ones());
        FAIL() << "junk was accepted";
    } catch (const Error& error) {
        EXPECT_EQ(error.status(), SCP_ERR_PARSE);
        EXPECT_NE(std::string(error.what()).find(junk.path()), std::string::npos);
    }
    try {
        load_mesh("/no/such/mesh.obj", Eigen::Vector3d::Ones());
        FAIL() << "a missing file was accepted";
    } catch (const Error& error) {
        EXPECT_EQ(error.status(), SCP_ERR_IO);
    }
}

TEST(Meshes, UrdfMeshPathsResolveRelativeAbsoluteAndFileUrls) {
    EXPECT_EQ(resolve_mesh_path("meshes/a.stl", "/robots/r/urdf/r.urdf"), "/robots/r/urdf/meshes/a.stl");
    EXPECT_EQ(resolve_mesh_path("../meshes/a.stl", "/robots/r/urdf/r.urdf"), "/robots/r/meshes/a.stl");
    EXPECT_EQ(resolve_mesh_path("/abs/a.obj", "/robots/r.urdf"), "/abs/a.obj");
    EXPECT_EQ(resolve_mesh_path("file:///abs/a.obj", "/robots/r.urdf"), "/abs/a.obj");
    try {
        resolve_mesh_path("package://surely_absent_pkg/a.stl", "/robots/r.urdf");
        FAIL() << "an absent package resolved";
    } catch (const Error& error) {
        EXPECT_EQ(error.status(), SCP_ERR_IO);
    }
}

TEST(SceneSeed, ObjectsMoveReproduciblyAndStayOnTheirSupport) {
    auto model = make_model(asset("robots/fetch.urdf"), asset("scenes/apartment.json"));
    SceneDesc first = model->scene, second = model->scene, third = model->scene;
    const int moved = randomize_objects(first, 11);
    randomize_objects(second, 11);
    randomize_objects(third, 12);
    EXPECT_GT(moved, static_cast<int>(model->object_elements.size()) * 8 / 10);
    bool any_differs = false;
    for (int e : model->object_elements) {
        EXPECT_TRUE(first.elements[e].pose.isApprox(second.elements[e].pose, 0.0)) << first.elements[e].name;
        EXPECT_DOUBLE_EQ(first.elements[e].pose.translation().z(), model->scene.elements[e].pose.translation().z());
        any_differs = any_differs || !first.elements[e].pose.isApprox(third.elements[e].pose, 1e-6);
    }
    EXPECT_TRUE(any_differs);
    for (size_t e = 0; e < first.elements.size(); ++e) {  // static elements never move
        if (!first.elements[e].movable()) {
            EXPECT_TRUE(first.elements[e].pose.isApprox(model->scene.elements[e].pose, 0.0));
        }
    }
}
