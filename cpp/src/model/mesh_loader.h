// Triangle meshes referenced by URDF files, read with Assimp (OBJ, STL in binary or ASCII, COLLADA, ...).
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <string>

#include "model/model.h"

namespace scp {

// Every triangle of every sub-mesh in the file, node transforms applied, vertices multiplied by scale.
// Throws Error(SCP_ERR_IO) for a file that cannot be opened, Error(SCP_ERR_PARSE) for one that is not a mesh.
std::shared_ptr<const TriangleMesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale);

// A URDF mesh filename as a file path: "package://NAME/REST" looks for a folder NAME in the URDF's folder and
// its ancestors (and as the URDF's folder or an ancestor itself), then in ROS_PACKAGE_PATH; "file://PATH" and
// absolute paths are used as given; anything else is relative to the URDF's folder.
std::string resolve_mesh_path(const std::string& filename, const std::string& urdf_path);

}  // namespace scp
