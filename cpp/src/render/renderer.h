// Draws a World from the robot's camera into RGB and body-id images. Shading is deliberately simple and
// deterministic: ambient + one directional Lambert light, each body's colour modulated by a metric checker
// pattern in its own frame, so a feature extractor sees when something moved or turned.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "render/gl_context.h"
#include "render/primitive_mesh.h"

namespace scp {

class World;
struct GlApi;  // render/gl_api.h: GL's own headers stay inside the render layer

struct RendererOptions {
    int width = 128;
    int height = 128;
    double fov_y_deg = 90.0;
    double near_clip = 0.02;
    double far_clip = 50.0;
    scp_gl_backend backend = SCP_GL_AUTO;
};

class Renderer {
public:
    Renderer(std::shared_ptr<const Model> model, const RendererOptions& options);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    const RendererOptions& options() const { return options_; }
    scp_gl_backend backend() const { return context_->backend(); }
    const std::string& gl_vendor() const { return vendor_; }
    const std::string& gl_renderer() const { return renderer_; }
    const std::string& gl_version() const { return version_; }
    const Model& model() const { return *model_; }

    // rgb: height * width * 3 bytes, row 0 at the top; body_ids: height * width or null.
    void render(const World& world, uint8_t* rgb, int32_t* body_ids);

private:
    struct Mesh {
        unsigned vertex_array = 0, vertex_buffer = 0, index_buffer = 0;
        int index_count = 0;
    };
    struct Instance {
        int body_id;
        int mesh;                      // index into meshes_: 0 box, 1 cylinder, 2 sphere, then mesh files
        Eigen::Isometry3d in_body;     // part origin in the body frame
        Eigen::Vector3f scale;         // unit mesh -> metric
        Eigen::Vector3f colour;
        float pattern_size;            // checker cell edge, m
        const Schedule* colour_schedule;  // the element's colour schedule, or null
        int texture = -1;              // index into textures_
        int texture_mode = 0;          // 0: checker, 1: texture projected across faces, 2: by texture coordinates
        float texture_size = 1.0f;     // m per image (mode 1)
    };

    // Fills instances_ and returns the meshes they index (primitives first), to be uploaded once.
    std::vector<PrimitiveMesh> build_instances();
    void create_gl_objects(const std::vector<PrimitiveMesh>& sources);
    void destroy_gl_objects();
    unsigned compile_program(const char* fragment_source);
    void check_gl(const char* what);

    std::shared_ptr<const Model> model_;
    RendererOptions options_;
    std::unique_ptr<GlContext> context_;
    std::unique_ptr<GlApi> gl_;
    std::string vendor_, renderer_, version_;
    std::vector<Instance> instances_;
    std::vector<Mesh> meshes_;
    std::vector<std::shared_ptr<const Texture>> texture_sources_;  // each distinct texture once
    std::vector<unsigned> textures_;                                // their GL names
    struct Program {  // a linked program and its uniforms' locations (-1: the program has none of that name)
        unsigned id = 0;
        int model = -1, view_projection = -1, normal = -1, scale = -1, colour = -1, body_id = -1, pattern = -1,
            light = -1, projected = -1, texture_size = -1;
    };
    Program programs_[2];  // 0: untextured parts (checker), 1: textured parts
    unsigned framebuffer_ = 0, colour_buffer_ = 0, id_buffer_ = 0, depth_buffer_ = 0;
    std::vector<uint8_t> rgb_rows_;
    std::vector<int32_t> id_rows_;
    std::vector<Eigen::Isometry3d> body_poses_;
};

}  // namespace scp
