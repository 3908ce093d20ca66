#include "render/primitive_mesh.h"

#include <cmath>

namespace scp {
namespace {

// A primitive's vertex: no texture coordinates (a texture on a primitive is projected in the shader) and white,
// so that the part's colour alone shows.
void add_vertex(PrimitiveMesh& mesh, float x, float y, float z, float nx, float ny, float nz) {
    mesh.vertices.insert(mesh.vertices.end(), {x, y, z, nx, ny, nz, 0.0f, 0.0f, 1.0f, 1.0f, 1.0f});
}

uint32_t vertex_count(const PrimitiveMesh& mesh) {
    return static_cast<uint32_t>(mesh.vertices.size() / PrimitiveMesh::kFloatsPerVertex);
}

}  // namespace

PrimitiveMesh make_box_mesh() {
    PrimitiveMesh mesh;
    for (int axis = 0; axis < 3; ++axis) {
        for (int sign = -1; sign <= 1; sign += 2) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const uint32_t first = vertex_count(mesh);
            const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (const auto& corner : corners) {
                float p[3], n[3] = {0, 0, 0};
                p[axis] = static_cast<float>(sign);
                p[u] = corner[0] * sign;  // flipping u keeps the winding counter-clockwise seen from outside
                p[v] = corner[1];
                n[axis] = static_cast<float>(sign);
                add_vertex(mesh, p[0], p[1], p[2], n[0], n[1], n[2]);
            }
            mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2, first, first + 2, first + 3});
        }
    }
    return mesh;
}

PrimitiveMesh make_cylinder_mesh(int segments) {
    PrimitiveMesh mesh;
    for (int i = 0; i <= segments; ++i) {  // side, smooth normals
        const float angle = 2.0f * static_cast<float>(M_PI) * i / segments;
        const float c = std::cos(angle), s = std::sin(angle);
        add_vertex(mesh, c, s, -1, c, s, 0);
        add_vertex(mesh, c, s, 1, c, s, 0);
    }
    for (int i = 0; i < segments; ++i) {
        const uint32_t a = 2 * i, b = a + 1, c = a + 2, d = a + 3;
        mesh.indices.insert(mesh.indices.end(), {a, c, d, a, d, b});
    }
    for (int sign = -1; sign <= 1; sign += 2) {  // caps, flat normals
        const uint32_t centre = vertex_count(mesh);
        add_vertex(mesh, 0, 0, static_cast<float>(sign), 0, 0, static_cast<float>(sign));
        for (int i = 0; i <= segments; ++i) {
            const float angle = 2.0f * static_cast<float>(M_PI) * i / segments;
            add_vertex(mesh, std::cos(angle), std::sin(angle), static_cast<float>(sign), 0, 0, static_cast<float>(sign));
        }
        for (int i = 0; i < segments; ++i) {
            const uint32_t a = centre + 1 + i, b = a + 1;
            if (sign > 0) mesh.indices.insert(mesh.indices.end(), {centre, a, b});
            else mesh.indices.insert(mesh.indices.end(), {centre, b, a});
        }
    }
    return mesh;
}

PrimitiveMesh make_sphere_mesh(int segments, int rings) {
    PrimitiveMesh mesh;
    for (int r = 0; r <= rings; ++r) {
        const float polar = static_cast<float>(M_PI) * r / rings;
        for (int i = 0; i <= segments; ++i) {
            const float azimuth = 2.0f * static_cast<float>(M_PI) * i / segments;
            const float x = std::sin(polar) * std::cos(azimuth), y = std::sin(polar) * std::sin(azimuth),
                        z = std::cos(polar);
            add_vertex(mesh, x, y, z, x, y, z);
        }
    }
    for (int r = 0; r < rings; ++r) {
        for (int i = 0; i < segments; ++i) {
            const uint32_t a = r * (segments + 1) + i, b = a + segments + 1;
            mesh.indices.insert(mesh.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
    return mesh;
}

PrimitiveMesh make_flat_mesh(const TriangleMesh& source, const TriangleMesh::Part& part) {
    PrimitiveMesh mesh;
    mesh.vertices.reserve(static_cast<size_t>(part.triangle_count) * 3 * PrimitiveMesh::kFloatsPerVertex);
    for (uint32_t t = part.first_triangle; t < part.first_triangle + part.triangle_count; ++t) {
        const auto& triangle = source.triangles[t];
        const Eigen::Vector3d& a = source.vertices[triangle[0]];
        const Eigen::Vector3d& b = source.vertices[triangle[1]];
        const Eigen::Vector3d& c = source.vertices[triangle[2]];
        const Eigen::Vector3d cross = (b - a).cross(c - a);
        if (!(cross.norm() > 0.0)) continue;  // degenerate: no area, no normal
        const Eigen::Vector3f n = cross.normalized().cast<float>();
        const uint32_t first = vertex_count(mesh);
        for (uint32_t index : triangle) {
            const Eigen::Vector3d& p = source.vertices[index];
            const std::array<float, 2> uv = source.uvs.empty() ? std::array<float, 2>{0.0f, 0.0f} : source.uvs[index];
            const Colour colour = source.colours.empty() ? Colour{1.0f, 1.0f, 1.0f} : source.colours[index];
            mesh.vertices.insert(mesh.vertices.end(),
                                 {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()), n.x(),
                                  n.y(), n.z(), uv[0], uv[1], colour[0], colour[1], colour[2]});
        }
        mesh.indices.insert(mesh.indices.end(), {first, first + 1, first + 2});
    }
    return mesh;
}

}  // namespace scp
