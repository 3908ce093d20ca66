#include "render/renderer.h"

#include <cmath>
#include <cstring>
#include <map>

#include "common/error.h"
#include "model/schedule.h"
#include "physics/world.h"
#include "render/gl_api.h"
#include "render/primitive_mesh.h"

namespace scp {
namespace {

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec3 colour;
uniform mat4 u_model;
uniform mat4 u_view_projection;
uniform mat3 u_normal_matrix;
uniform vec3 u_scale;
out vec3 v_world_normal;
out vec3 v_local_normal;
out vec3 v_local_position;
out vec2 v_uv;
flat out vec3 v_colour;
void main() {
    v_world_normal = u_normal_matrix * normal;
    v_local_normal = normal;
    v_local_position = position * u_scale;
    v_uv = uv;
    v_colour = colour;
    gl_Position = u_view_projection * (u_model * vec4(position, 1.0));
}
)";

// Two programs share the vertex shader. Untextured parts are their colour under a metric checker, which uses
// the two local coordinates across the face (dropping the one along its normal), so a face lying exactly on a
// cell boundary does not flicker. The vertex colour (a mesh's own, else white) is flat (a triangle takes its
// first vertex's): interpolating a constant is not exact, and untextured parts keep the exact colours they had
// before meshes carried colours.
const char* kCheckerFragmentShader = R"(#version 330 core
in vec3 v_world_normal;
in vec3 v_local_normal;
in vec3 v_local_position;
flat in vec3 v_colour;
uniform vec3 u_colour;
uniform int u_body_id;
uniform float u_pattern_size;
uniform vec3 u_light_direction;
layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_body_id;
void main() {
    vec3 n = normalize(v_world_normal);
    float lambert = max(dot(n, -u_light_direction), 0.0);
    vec3 a = abs(v_local_normal);
    vec2 across = a.x >= a.y && a.x >= a.z ? v_local_position.yz
                : (a.y >= a.z ? v_local_position.xz : v_local_position.xy);
    vec2 cell = floor(across / u_pattern_size);
    float checker = mod(cell.x + cell.y, 2.0);
    vec3 colour = u_colour * v_colour * (0.5 + 0.5 * lambert) * (0.8 + 0.2 * checker);
    out_colour = vec4(colour, 1.0);
    out_body_id = u_body_id;
}
)";

// Textured parts are their colour times the texture: a mesh's by its texture coordinates (u_projected 0), a
// primitive's projected across each face like the checker, one image per u_texture_size metres (1).
const char* kTexturedFragmentShader = R"(#version 330 core
in vec3 v_world_normal;
in vec3 v_local_normal;
in vec3 v_local_position;
in vec2 v_uv;
flat in vec3 v_colour;
uniform vec3 u_colour;
uniform int u_body_id;
uniform vec3 u_light_direction;
uniform int u_projected;
uniform float u_texture_size;
uniform sampler2D u_texture;
layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_body_id;
void main() {
    vec3 n = normalize(v_world_normal);
    float lambert = max(dot(n, -u_light_direction), 0.0);
    vec3 a = abs(v_local_normal);
    vec2 across = a.x >= a.y && a.x >= a.z ? v_local_position.yz
                : (a.y >= a.z ? v_local_position.xz : v_local_position.xy);
    vec2 coordinates = u_projected == 1 ? across / u_texture_size : v_uv;
    vec3 colour = u_colour * v_colour * texture(u_texture, coordinates).rgb * (0.5 + 0.5 * lambert);
    out_colour = vec4(colour, 1.0);
    out_body_id = u_body_id;
}
)";

constexpr float kBackground[4] = {0.78f, 0.82f, 0.88f, 1.0f};

float pattern_for(SceneCategory category) {
    switch (category) {
        case SceneCategory::Floor: return 0.5f;
        case SceneCategory::Wall: return 0.4f;
        case SceneCategory::Furniture: return 0.15f;
        case SceneCategory::Fixture:  // a fixture must look like an object: only moving it tells them apart
        case SceneCategory::Object: return 0.03f;
    }
    return 0.1f;
}

Eigen::Matrix4f look_along(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward_in, const Eigen::Vector3d& up_hint) {
    const Eigen::Vector3d forward = forward_in.normalized();
    Eigen::Vector3d up = up_hint;
    if (std::fabs(forward.dot(up)) > 0.999) up = Eigen::Vector3d::UnitX();  // looking straight up or down
    const Eigen::Vector3d side = forward.cross(up).normalized();
    const Eigen::Vector3d true_up = side.cross(forward);
    Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
    view.block<1, 3>(0, 0) = side.transpose();
    view.block<1, 3>(1, 0) = true_up.transpose();
    view.block<1, 3>(2, 0) = -forward.transpose();
    view(0, 3) = -side.dot(eye);
    view(1, 3) = -true_up.dot(eye);
    view(2, 3) = forward.dot(eye);
    return view.cast<float>();
}

Eigen::Matrix4f perspective(double fov_y_deg, double aspect, double near_clip, double far_clip) {
    const double f = 1.0 / std::tan(0.5 * fov_y_deg * M_PI / 180.0);
    Eigen::Matrix4d projection = Eigen::Matrix4d::Zero();
    projection(0, 0) = f / aspect;
    projection(1, 1) = f;
    projection(2, 2) = (far_clip + near_clip) / (near_clip - far_clip);
    projection(2, 3) = 2.0 * far_clip * near_clip / (near_clip - far_clip);
    projection(3, 2) = -1.0;
    return projection.cast<float>();
}

void check_options(const RendererOptions& o) {
    if (o.width < 1 || o.width > 8192 || o.height < 1 || o.height > 8192)
        fail(SCP_ERR_INVALID_ARGUMENT, "renderer: width and height must lie in [1, 8192], got " +
                                           std::to_string(o.width) + " x " + std::to_string(o.height));
    if (!(o.fov_y_deg > 0.0 && o.fov_y_deg < 180.0))
        fail(SCP_ERR_INVALID_ARGUMENT, "renderer: fov_y_deg must lie in (0, 180)");
    if (!(o.near_clip > 0.0 && o.far_clip > o.near_clip && std::isfinite(o.far_clip)))
        fail(SCP_ERR_INVALID_ARGUMENT, "renderer: need 0 < near_clip < far_clip (finite)");
}

}  // namespace

namespace {

// Holds a GL context current for one call and releases it however the call ends, so that a Renderer is tied
// to no thread between calls: any one thread at a time may use it, and any thread may free it.
class CurrentFor {
public:
    explicit CurrentFor(GlContext& context) : context_(context) { context_.make_current(); }
    ~CurrentFor() { context_.release_current(); }
    CurrentFor(const CurrentFor&) = delete;
    CurrentFor& operator=(const CurrentFor&) = delete;

private:
    GlContext& context_;
};

}  // namespace

Renderer::Renderer(std::shared_ptr<const Model> model, const RendererOptions& options)
    : model_(std::move(model)), options_(options) {
    check_options(options_);
    context_ = create_gl_context(options_.backend);
    const CurrentFor current(*context_);
    const std::string name = context_->description();
    gl_ = std::make_unique<GlApi>();
    gl_->load(context_->loader(), name);
    auto text = [this](GLenum what) {
        const GLubyte* value = gl_->GetString(what);
        return value ? std::string(reinterpret_cast<const char*>(value)) : std::string("?");
    };
    vendor_ = text(GL_VENDOR);
    renderer_ = text(GL_RENDERER);
    version_ = text(GL_VERSION);
    const std::vector<PrimitiveMesh> meshes = build_instances();
    try {
        create_gl_objects(meshes);
    } catch (...) {
        destroy_gl_objects();
        throw;
    }
    rgb_rows_.resize(static_cast<size_t>(options_.width) * options_.height * 3);
    id_rows_.resize(static_cast<size_t>(options_.width) * options_.height);
    body_poses_.resize(model_->bodies.size() + 1, Eigen::Isometry3d::Identity());
}

Renderer::~Renderer() {
    try {
        const CurrentFor current(*context_);
        destroy_gl_objects();
    } catch (...) {
        // Destructors must not throw; a context that cannot be made current has nothing left to free.
    }
}

std::vector<PrimitiveMesh> Renderer::build_instances() {
    std::vector<PrimitiveMesh> meshes = {make_box_mesh(), make_cylinder_mesh(24), make_sphere_mesh(24, 12)};
    std::map<const Texture*, int> texture_index;
    auto texture_of = [this, &texture_index](const std::shared_ptr<const Texture>& texture) {
        auto found = texture_index.find(texture.get());
        if (found != texture_index.end()) return found->second;
        texture_sources_.push_back(texture);
        return texture_index[texture.get()] = static_cast<int>(texture_sources_.size()) - 1;
    };
    auto add = [&](int body_id, const Shape& shape, float pattern, const Schedule* colour_schedule) {
        Instance instance;
        instance.body_id = body_id;
        instance.colour_schedule = colour_schedule;
        instance.in_body = shape.origin;
        instance.colour = Eigen::Vector3f(shape.colour[0], shape.colour[1], shape.colour[2]);
        instance.pattern_size = pattern;
        instance.texture_size = static_cast<float>(shape.texture_size);
        switch (shape.type) {
            case ShapeType::Box:
                instance.mesh = 0;
                instance.scale = (shape.size * 0.5).cast<float>();
                break;
            case ShapeType::Cylinder:
                instance.mesh = 1;
                instance.scale = Eigen::Vector3f(shape.radius, shape.radius, 0.5 * shape.length);
                break;
            case ShapeType::Sphere:
                instance.mesh = 2;
                instance.scale = Eigen::Vector3f::Constant(static_cast<float>(shape.radius));
                break;
            case ShapeType::Mesh: {
                // A mesh with colours of its own shows them (as RViz shows a COLLADA file's); one without takes
                // the URDF's or scene's colour. Each part is drawn with its own texture, else the shape's.
                const TriangleMesh& mesh = *shape.mesh;
                if (mesh.has_own_colours) instance.colour = Eigen::Vector3f::Ones();
                instance.scale = Eigen::Vector3f::Ones();
                for (const TriangleMesh::Part& part : mesh.parts) {
                    Instance drawn = instance;
                    drawn.mesh = static_cast<int>(meshes.size());
                    meshes.push_back(make_flat_mesh(mesh, part));
                    if (part.texture >= 0) {
                        drawn.texture = texture_of(mesh.textures[part.texture]);
                        drawn.texture_mode = 2;
                    } else if (shape.texture && !mesh.uvs.empty()) {
                        drawn.texture = texture_of(shape.texture);
                        drawn.texture_mode = 2;
                    }
                    instances_.push_back(drawn);
                }
                return;
            }
        }
        if (shape.texture) {
            instance.texture = texture_of(shape.texture);
            instance.texture_mode = 1;
        }
        instances_.push_back(instance);
    };
    for (size_t link = 0; link < model_->robot.links.size(); ++link)
        for (const Shape& visual : model_->robot.links[link].visuals)
            add(model_->robot_body_id(static_cast<int>(link)), visual, 0.05f, nullptr);
    for (size_t e = 0; e < model_->scene.elements.size(); ++e) {
        const SceneElement& element = model_->scene.elements[e];
        const Schedule* colour_schedule = element.schedule.kind == ScheduleKind::Recolour ? &element.schedule : nullptr;
        for (const Shape& part : element.parts)
            add(model_->element_body_id(static_cast<int>(e)), part, pattern_for(element.category), colour_schedule);
    }
    return meshes;
}

unsigned Renderer::compile_program(const char* fragment_source) {
    auto compile = [this](GLenum type, const char* source) {
        const GLuint shader = gl_->CreateShader(type);
        gl_->ShaderSource(shader, 1, &source, nullptr);
        gl_->CompileShader(shader);
        GLint ok = 0;
        gl_->GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
        if (!ok) {
            char log[2048] = {0};
            gl_->GetShaderInfoLog(shader, sizeof log - 1, nullptr, log);
            gl_->DeleteShader(shader);
            fail(SCP_ERR_GL, std::string("renderer: shader compilation failed: ") + log);
        }
        return shader;
    };
    const GLuint vertex = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fragment = compile(GL_FRAGMENT_SHADER, fragment_source);
    const GLuint program = gl_->CreateProgram();
    gl_->AttachShader(program, vertex);
    gl_->AttachShader(program, fragment);
    gl_->LinkProgram(program);
    gl_->DeleteShader(vertex);
    gl_->DeleteShader(fragment);
    GLint ok = 0;
    gl_->GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {0};
        gl_->GetProgramInfoLog(program, sizeof log - 1, nullptr, log);
        gl_->DeleteProgram(program);
        fail(SCP_ERR_GL, std::string("renderer: shader link failed: ") + log);
    }
    return program;
}

void Renderer::create_gl_objects(const std::vector<PrimitiveMesh>& sources) {
    const char* fragment_shaders[2] = {kCheckerFragmentShader, kTexturedFragmentShader};
    for (int p = 0; p < 2; ++p) {
        Program& program = programs_[p];
        program.id = compile_program(fragment_shaders[p]);
        program.model = gl_->GetUniformLocation(program.id, "u_model");
        program.view_projection = gl_->GetUniformLocation(program.id, "u_view_projection");
        program.normal = gl_->GetUniformLocation(program.id, "u_normal_matrix");
        program.scale = gl_->GetUniformLocation(program.id, "u_scale");
        program.colour = gl_->GetUniformLocation(program.id, "u_colour");
        program.body_id = gl_->GetUniformLocation(program.id, "u_body_id");
        program.pattern = gl_->GetUniformLocation(program.id, "u_pattern_size");
        program.light = gl_->GetUniformLocation(program.id, "u_light_direction");
        program.projected = gl_->GetUniformLocation(program.id, "u_projected");
        program.texture_size = gl_->GetUniformLocation(program.id, "u_texture_size");
    }
    gl_->UseProgram(programs_[1].id);
    gl_->Uniform1i(gl_->GetUniformLocation(programs_[1].id, "u_texture"), 0);  // texture unit 0

    // Each texture once, with mipmaps so that a distant textured wall averages rather than aliases.
    textures_.assign(texture_sources_.size(), 0);
    for (size_t t = 0; t < texture_sources_.size(); ++t) {
        const Texture& image = *texture_sources_[t];
        gl_->GenTextures(1, &textures_[t]);
        gl_->BindTexture(GL_TEXTURE_2D, textures_[t]);
        gl_->PixelStorei(GL_UNPACK_ALIGNMENT, 1);
        gl_->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                       image.rgba.data());
        gl_->GenerateMipmap(GL_TEXTURE_2D);
        gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
        gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    }
    gl_->BindTexture(GL_TEXTURE_2D, 0);

    meshes_.assign(sources.size(), Mesh{});
    for (size_t m = 0; m < sources.size(); ++m) {
        Mesh& mesh = meshes_[m];
        gl_->GenVertexArrays(1, &mesh.vertex_array);
        gl_->BindVertexArray(mesh.vertex_array);
        gl_->GenBuffers(1, &mesh.vertex_buffer);
        gl_->BindBuffer(GL_ARRAY_BUFFER, mesh.vertex_buffer);
        gl_->BufferData(GL_ARRAY_BUFFER, sources[m].vertices.size() * sizeof(float), sources[m].vertices.data(),
                       GL_STATIC_DRAW);
        gl_->GenBuffers(1, &mesh.index_buffer);
        gl_->BindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.index_buffer);
        gl_->BufferData(GL_ELEMENT_ARRAY_BUFFER, sources[m].indices.size() * sizeof(uint32_t),
                       sources[m].indices.data(), GL_STATIC_DRAW);
        const GLsizei stride = PrimitiveMesh::kFloatsPerVertex * sizeof(float);
        const int sizes[4] = {3, 3, 2, 3};  // position, normal, uv, colour
        size_t offset = 0;
        for (GLuint attribute = 0; attribute < 4; ++attribute) {
            gl_->VertexAttribPointer(attribute, sizes[attribute], GL_FLOAT, GL_FALSE, stride,
                                    reinterpret_cast<void*>(offset * sizeof(float)));
            gl_->EnableVertexAttribArray(attribute);
            offset += sizes[attribute];
        }
        mesh.index_count = static_cast<int>(sources[m].indices.size());
    }
    gl_->BindVertexArray(0);

    gl_->GenFramebuffers(1, &framebuffer_);
    gl_->BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    auto attach = [this](unsigned& buffer, GLenum format, GLenum attachment) {
        gl_->GenRenderbuffers(1, &buffer);
        gl_->BindRenderbuffer(GL_RENDERBUFFER, buffer);
        gl_->RenderbufferStorage(GL_RENDERBUFFER, format, options_.width, options_.height);
        gl_->FramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, buffer);
    };
    attach(colour_buffer_, GL_RGBA8, GL_COLOR_ATTACHMENT0);
    attach(id_buffer_, GL_R32I, GL_COLOR_ATTACHMENT1);
    attach(depth_buffer_, GL_DEPTH_COMPONENT24, GL_DEPTH_ATTACHMENT);
    const GLenum status = gl_->CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        fail(SCP_ERR_GL, "renderer: framebuffer incomplete (status 0x" + std::to_string(status) + ")");
    const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    gl_->DrawBuffers(2, buffers);
    check_gl("creating GL objects");
}

void Renderer::destroy_gl_objects() {
    if (!gl_->DeleteBuffers) return;
    for (Mesh& mesh : meshes_) {
        if (mesh.vertex_buffer) gl_->DeleteBuffers(1, &mesh.vertex_buffer);
        if (mesh.index_buffer) gl_->DeleteBuffers(1, &mesh.index_buffer);
        if (mesh.vertex_array) gl_->DeleteVertexArrays(1, &mesh.vertex_array);
        mesh = Mesh{};
    }
    for (unsigned* buffer : {&colour_buffer_, &id_buffer_, &depth_buffer_})
        if (*buffer) gl_->DeleteRenderbuffers(1, buffer);
    for (unsigned& texture : textures_)
        if (texture) gl_->DeleteTextures(1, &texture);
    textures_.clear();
    if (framebuffer_) gl_->DeleteFramebuffers(1, &framebuffer_);
    for (Program& program : programs_) {
        if (program.id) gl_->DeleteProgram(program.id);
        program = Program{};
    }
    colour_buffer_ = id_buffer_ = depth_buffer_ = framebuffer_ = 0;
}

void Renderer::check_gl(const char* what) {
    const GLenum error = gl_->GetError();
    if (error != GL_NO_ERROR) fail(SCP_ERR_GL, std::string("renderer: GL error 0x") + std::to_string(error) + " while " + what);
}

void Renderer::render(const World& world, uint8_t* rgb, int32_t* body_ids) {
    if (world.model_ptr().get() != model_.get() && world.model().fingerprint != model_->fingerprint)
        fail(SCP_ERR_INVALID_ARGUMENT, "render: the world was built from another model than the renderer");
    const CurrentFor current(*context_);
    const int width = options_.width, height = options_.height;

    for (size_t id = 1; id <= model_->bodies.size(); ++id) body_poses_[id] = world.body_pose(static_cast<int>(id));
    const Eigen::Isometry3d camera = body_poses_[model_->camera_body_id] * model_->camera_offset;
    const Eigen::Matrix4f view_projection =
        perspective(options_.fov_y_deg, static_cast<double>(width) / height, options_.near_clip, options_.far_clip) *
        look_along(camera.translation(), camera.linear().col(0), Eigen::Vector3d::UnitZ());

    gl_->BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_->Viewport(0, 0, width, height);
    gl_->Enable(GL_DEPTH_TEST);
    gl_->DepthFunc(GL_LESS);
    gl_->ClearBufferfv(GL_COLOR, 0, kBackground);
    const GLint no_body[4] = {0, 0, 0, 0};
    gl_->ClearBufferiv(GL_COLOR, 1, no_body);
    gl_->Clear(GL_DEPTH_BUFFER_BIT);
    const Eigen::Vector3f light = Eigen::Vector3f(-0.45f, -0.3f, -0.84f).normalized();
    // Untextured parts first, in the order of the model (as before textures existed, so that a scene without
    // any renders the same bytes), then the textured ones.
    int bound_mesh = -1;
    for (int pass = 0; pass < 2; ++pass) {
        const Program& program = programs_[pass];
        bool used = false;
        for (const Instance& instance : instances_) {
            if ((instance.texture_mode != 0) != (pass == 1)) continue;
            if (!used) {
                gl_->UseProgram(program.id);
                gl_->UniformMatrix4fv(program.view_projection, 1, GL_FALSE, view_projection.data());
                gl_->Uniform3fv(program.light, 1, light.data());
                used = true;
            }
            const Eigen::Isometry3d pose = body_poses_[instance.body_id] * instance.in_body;
            Eigen::Matrix4f model_matrix = pose.matrix().cast<float>();
            model_matrix.block<3, 3>(0, 0) = model_matrix.block<3, 3>(0, 0) * instance.scale.asDiagonal();
            const Eigen::Matrix3f normal_matrix =
                pose.linear().cast<float>() * instance.scale.cwiseInverse().asDiagonal();
            if (instance.mesh != bound_mesh) {
                gl_->BindVertexArray(meshes_[instance.mesh].vertex_array);
                bound_mesh = instance.mesh;
            }
            gl_->UniformMatrix4fv(program.model, 1, GL_FALSE, model_matrix.data());
            gl_->UniformMatrix3fv(program.normal, 1, GL_FALSE, normal_matrix.data());
            gl_->Uniform3fv(program.scale, 1, instance.scale.data());
            if (instance.colour_schedule) {
                // Each part goes from its own colour to the schedule's and back (model/schedule.h).
                const float w = static_cast<float>(schedule_colour_weight(*instance.colour_schedule, world.time()));
                const Eigen::Vector3f target(instance.colour_schedule->colour[0], instance.colour_schedule->colour[1],
                                             instance.colour_schedule->colour[2]);
                const Eigen::Vector3f colour = (1.0f - w) * instance.colour + w * target;
                gl_->Uniform3fv(program.colour, 1, colour.data());
            } else {
                gl_->Uniform3fv(program.colour, 1, instance.colour.data());
            }
            gl_->Uniform1i(program.body_id, instance.body_id);
            if (pass == 0) {
                gl_->Uniform1f(program.pattern, instance.pattern_size);
            } else {
                gl_->Uniform1i(program.projected, instance.texture_mode == 1 ? 1 : 0);
                gl_->Uniform1f(program.texture_size, instance.texture_size);
                gl_->ActiveTexture(GL_TEXTURE0);
                gl_->BindTexture(GL_TEXTURE_2D, textures_[instance.texture]);
            }
            gl_->DrawElements(GL_TRIANGLES, meshes_[instance.mesh].index_count, GL_UNSIGNED_INT, nullptr);
        }
    }
    gl_->BindVertexArray(0);

    // GL rows run bottom-up; callers get row 0 at the top.
    gl_->PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_->ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl_->ReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, rgb_rows_.data());
    const size_t rgb_row = static_cast<size_t>(width) * 3;
    for (int y = 0; y < height; ++y)
        std::memcpy(rgb + static_cast<size_t>(y) * rgb_row, rgb_rows_.data() + static_cast<size_t>(height - 1 - y) * rgb_row,
                    rgb_row);
    if (body_ids) {
        gl_->ReadBuffer(GL_COLOR_ATTACHMENT1);
        gl_->ReadPixels(0, 0, width, height, GL_RED_INTEGER, GL_INT, id_rows_.data());
        for (int y = 0; y < height; ++y)
            std::memcpy(body_ids + static_cast<size_t>(y) * width, id_rows_.data() + static_cast<size_t>(height - 1 - y) * width,
                        static_cast<size_t>(width) * sizeof(int32_t));
    }
    check_gl("rendering");
}

}  // namespace scp
