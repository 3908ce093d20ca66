#include "model/mesh_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace scp {

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
    {
        std::ifstream probe(path, std::ios::binary);
        if (!probe) fail(SCP_ERR_IO, "cannot open mesh file '" + path + "'");
    }
    Assimp::Importer importer;
    // PreTransformVertices flattens the node hierarchy into mesh coordinates; points and lines are dropped.
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                       aiProcess_PreTransformVertices | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
        fail(SCP_ERR_PARSE, "cannot read mesh '" + path + "': " + importer.GetErrorString());
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->path = path;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* part = scene->mMeshes[m];
        const uint32_t first = static_cast<uint32_t>(mesh->vertices.size());
        for (unsigned v = 0; v < part->mNumVertices; ++v) {
            const aiVector3D& p = part->mVertices[v];
            const Eigen::Vector3d vertex = Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale);
            if (!vertex.allFinite()) fail(SCP_ERR_PARSE, "mesh '" + path + "' has a vertex that is not finite");
            mesh->vertices.push_back(vertex);
        }
        for (unsigned f = 0; f < part->mNumFaces; ++f) {
            const aiFace& face = part->mFaces[f];
            if (face.mNumIndices != 3) continue;
            mesh->triangles.push_back({first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
        }
    }
    if (mesh->triangles.empty()) fail(SCP_ERR_PARSE, "mesh '" + path + "' has no triangles");
    return mesh;
}

std::string resolve_mesh_path(const std::string& filename, const std::string& urdf_path) {
    namespace fs = std::filesystem;
    const fs::path urdf_folder = fs::absolute(fs::path(urdf_path)).parent_path();
    const std::string package_prefix = "package://", file_prefix = "file://";
    if (filename.rfind(file_prefix, 0) == 0) return filename.substr(file_prefix.size());
    if (filename.rfind(package_prefix, 0) != 0) {
        const fs::path given(filename);
        return given.is_absolute() ? filename : (urdf_folder / given).lexically_normal().string();
    }
    const std::string rest = filename.substr(package_prefix.size());
    const size_t slash = rest.find('/');
    const std::string package = rest.substr(0, slash);
    const std::string inside = slash == std::string::npos ? std::string() : rest.substr(slash + 1);
    std::vector<fs::path> candidates;
    for (fs::path folder = urdf_folder; !folder.empty(); folder = folder.parent_path()) {
        if (folder.filename() == package) candidates.push_back(folder);
        candidates.push_back(folder / package);
        if (folder == folder.root_path()) break;
    }
    if (const char* ros_paths = std::getenv("ROS_PACKAGE_PATH")) {
        std::stringstream list(ros_paths);
        for (std::string entry; std::getline(list, entry, ':');)
            if (!entry.empty()) candidates.push_back(fs::path(entry) / package);
    }
    for (const fs::path& root : candidates) {
        std::error_code ignored;
        if (fs::exists(root / inside, ignored)) return (root / inside).lexically_normal().string();
    }
    fail(SCP_ERR_IO, "mesh '" + filename + "': package '" + package +
                         "' not found in the URDF's folder, its ancestors or ROS_PACKAGE_PATH");
}

}  // namespace scp
