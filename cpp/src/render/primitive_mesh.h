// GPU-ready meshes: unit meshes for the three primitive shapes, scaled per instance: box [-1, 1]^3, cylinder of radius 1 and
// z in [-1, 1], sphere of radius 1; and the parts of mesh files. Vertices carry position, normal, texture
// coordinates and colour; faces are wound counter-clockwise.
#pragma once

#include <cstdint>
#include <vector>

#include "model/model.h"

namespace scp {

struct PrimitiveMesh {
    static constexpr int kFloatsPerVertex = 11;
    std::vector<float> vertices;  // x, y, z, nx, ny, nz, u, v, r, g, b per vertex
    std::vector<uint32_t> indices;
};

PrimitiveMesh make_box_mesh();
PrimitiveMesh make_cylinder_mesh(int segments);
PrimitiveMesh make_sphere_mesh(int segments, int rings);
// One part of a mesh file's triangles with flat normals (three vertices per triangle), in metres: drawn at
// scale 1, with the file's texture coordinates and colours (white where it has none).
PrimitiveMesh make_flat_mesh(const TriangleMesh& source, const TriangleMesh::Part& part);

}  // namespace scp
