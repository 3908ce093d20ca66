// GPU-ready meshes: unit meshes for the three primitive shapes, scaled per instance: box [-1, 1]^3, cylinder of radius 1 and
// z in [-1, 1], sphere of radius 1. Vertices carry position and normal; faces are wound counter-clockwise.
#pragma once

#include <cstdint>
#include <vector>

#include "model/model.h"

namespace scp {

struct PrimitiveMesh {
    std::vector<float> vertices;  // x, y, z, nx, ny, nz per vertex
    std::vector<uint32_t> indices;
};

PrimitiveMesh make_box_mesh();
PrimitiveMesh make_cylinder_mesh(int segments);
PrimitiveMesh make_sphere_mesh(int segments, int rings);
// A mesh file's triangles with flat normals (three vertices per triangle), in metres: drawn at scale 1.
PrimitiveMesh make_flat_mesh(const TriangleMesh& source);

}  // namespace scp
