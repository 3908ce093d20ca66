#include "model/mesh_loader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.h"
#include "model/texture_loader.h"

namespace scp {

namespace {

// Assimp gives every mesh a material; one it made up itself (a file without materials, such as STL) is named so.
// (A material without a name, as glTF allows, is the file's own.)
bool is_default_material(const aiMaterial* material) {
    aiString name;
    return material->Get(AI_MATKEY_NAME, name) == AI_SUCCESS && std::string(name.C_Str()) == AI_DEFAULT_MATERIAL_NAME;
}

// The diffuse texture of a material: a file beside the mesh, or one embedded in it ("*N" or by its name).
std::shared_ptr<const Texture> diffuse_texture(const aiScene* scene, const aiMaterial* material,
                                               const std::string& mesh_path) {
    aiString name;
    if (material->GetTexture(aiTextureType_DIFFUSE, 0, &name) != AI_SUCCESS || name.length == 0) return nullptr;
    const std::string reference = name.C_Str();
    if (const aiTexture* embedded = scene->GetEmbeddedTexture(name.C_Str())) {
        const std::string source = mesh_path + "#" + reference;
        if (embedded->mHeight == 0)  // compressed: mWidth bytes of an image file
            return decode_texture(reinterpret_cast<const uint8_t*>(embedded->pcData), embedded->mWidth, source);
        auto texture = std::make_shared<Texture>();  // raw texels, top row first
        texture->source = source;
        texture->width = static_cast<int>(embedded->mWidth);
        texture->height = static_cast<int>(embedded->mHeight);
        texture->rgba.resize(static_cast<size_t>(texture->width) * texture->height * 4);
        for (int y = 0; y < texture->height; ++y)
            for (int x = 0; x < texture->width; ++x) {
                const aiTexel& texel = embedded->pcData[static_cast<size_t>(y) * texture->width + x];
                uint8_t* out = &texture->rgba[(static_cast<size_t>(texture->height - 1 - y) * texture->width + x) * 4];
                out[0] = texel.r, out[1] = texel.g, out[2] = texel.b, out[3] = texel.a;
            }
        return texture;
    }
    namespace fs = std::filesystem;
    std::string file = reference;
    std::replace(file.begin(), file.end(), '\\', '/');
    const fs::path given(file);
    const fs::path resolved = given.is_absolute() ? given : fs::path(mesh_path).parent_path() / given;
    try {
        return load_texture(resolved.lexically_normal().string());
    } catch (const Error& error) {
        fail(error.status(), "mesh '" + mesh_path + "': texture '" + reference + "': " + error.what());
    }
}

}  // namespace

std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale) {
    {
        std::ifstream probe(path, std::ios::binary);
        std::error_code ignored;
        if (!probe || !std::filesystem::is_regular_file(path, ignored))
            fail(SCP_ERR_IO, "cannot open mesh file '" + path + "'");
    }
    Assimp::Importer importer;
    // PreTransformVertices flattens the node hierarchy into mesh coordinates; points and lines are dropped.
    const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                       aiProcess_PreTransformVertices | aiProcess_SortByPType);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
        fail(SCP_ERR_PARSE, "cannot read mesh '" + path + "': " + importer.GetErrorString());
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->path = path;
    std::map<const aiMaterial*, int> texture_of;  // a material's texture, loaded once
    bool any_uvs = false;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) any_uvs = any_uvs || scene->mMeshes[m]->HasTextureCoords(0);
    for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
        const aiMesh* part = scene->mMeshes[m];
        const aiMaterial* material = part->mMaterialIndex < scene->mNumMaterials
                                         ? scene->mMaterials[part->mMaterialIndex] : nullptr;
        Colour diffuse{1.0f, 1.0f, 1.0f};
        bool coloured = false;
        int texture = -1;
        if (material && !is_default_material(material)) {
            aiColor4D colour;
            if (material->Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS) {
                diffuse = {colour.r, colour.g, colour.b};
                coloured = true;
            }
            auto known = texture_of.find(material);
            if (known == texture_of.end()) {
                std::shared_ptr<const Texture> image = part->HasTextureCoords(0) ? diffuse_texture(scene, material, path)
                                                                                 : nullptr;
                int index = -1;
                if (image) {
                    index = static_cast<int>(mesh->textures.size());
                    mesh->textures.push_back(image);
                }
                known = texture_of.emplace(material, index).first;
            }
            texture = known->second;
            if (texture >= 0) coloured = true;
        }
        const bool vertex_colours = part->HasVertexColors(0);
        mesh->has_own_colours = mesh->has_own_colours || coloured || vertex_colours;
        const uint32_t first = static_cast<uint32_t>(mesh->vertices.size());
        for (unsigned v = 0; v < part->mNumVertices; ++v) {
            const aiVector3D& p = part->mVertices[v];
            const Eigen::Vector3d vertex = Eigen::Vector3d(p.x, p.y, p.z).cwiseProduct(scale);
            if (!vertex.allFinite()) fail(SCP_ERR_PARSE, "mesh '" + path + "' has a vertex that is not finite");
            mesh->vertices.push_back(vertex);
            if (any_uvs) {
                const aiVector3D uv = part->HasTextureCoords(0) ? part->mTextureCoords[0][v] : aiVector3D(0, 0, 0);
                mesh->uvs.push_back({uv.x, uv.y});
            }
            if (vertex_colours) {
                const aiColor4D& c = part->mColors[0][v];
                mesh->colours.push_back({c.r * diffuse[0], c.g * diffuse[1], c.b * diffuse[2]});
            } else {
                mesh->colours.push_back(diffuse);
            }
        }
        TriangleMesh::Part range;
        range.first_triangle = static_cast<uint32_t>(mesh->triangles.size());
        range.texture = texture;
        for (unsigned f = 0; f < part->mNumFaces; ++f) {
            const aiFace& face = part->mFaces[f];
            if (face.mNumIndices != 3) continue;
            mesh->triangles.push_back({first + face.mIndices[0], first + face.mIndices[1], first + face.mIndices[2]});
        }
        range.triangle_count = static_cast<uint32_t>(mesh->triangles.size()) - range.first_triangle;
        if (range.triangle_count > 0) mesh->parts.push_back(range);
    }
    if (mesh->triangles.empty()) fail(SCP_ERR_PARSE, "mesh '" + path + "' has no triangles");
    if (!mesh->has_own_colours) mesh->colours.clear();  // the shape's colour, as before materials were read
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
