// The C ABI, renderer: the scp_renderer_* entry points of scpcore.h (see common_api.cpp for
// the conventions).
#include "capi/internal.h"

using namespace scp::capi;

extern "C" {

void scp_renderer_options_default(scp_renderer_options* options) {
    if (!options) return;
    const scp::RendererOptions defaults;
    options->width = defaults.width;
    options->height = defaults.height;
    options->fov_y_deg = defaults.fov_y_deg;
    options->near_clip = defaults.near_clip;
    options->far_clip = defaults.far_clip;
    options->backend = defaults.backend;
}

scp_status scp_renderer_create(const scp_model* model, const scp_renderer_options* options,
                               scp_renderer** out_renderer) {
    if (out_renderer) *out_renderer = nullptr;
    return guarded([&] {
        model_of(model);
        require(options, "options");
        require(out_renderer, "out_renderer");
        *out_renderer = new scp_renderer{std::make_unique<scp::Renderer>(model->model, parse_renderer_options(options))};
    });
}

void scp_renderer_free(scp_renderer* renderer) { delete renderer; }

scp_status scp_renderer_get_info(const scp_renderer* renderer, scp_renderer_info* out_info) {
    return guarded([&] {
        require(renderer, "renderer");
        require(out_info, "out_info");
        const scp::Renderer& r = *renderer->renderer;
        out_info->backend = r.backend();
        out_info->width = r.options().width;
        out_info->height = r.options().height;
        copy_text(out_info->gl_vendor, sizeof out_info->gl_vendor, r.gl_vendor());
        copy_text(out_info->gl_renderer, sizeof out_info->gl_renderer, r.gl_renderer());
        copy_text(out_info->gl_version, sizeof out_info->gl_version, r.gl_version());
    });
}

scp_status scp_render(scp_renderer* renderer, const scp_world* world, uint8_t* rgb, size_t rgb_size,
                      int32_t* body_ids, size_t body_ids_size) {
    return guarded([&] {
        require(renderer, "renderer");
        const scp::World& w = world_of(world);
        require(rgb, "rgb");
        scp::Renderer& r = *renderer->renderer;
        const size_t pixels = static_cast<size_t>(r.options().width) * r.options().height;
        require_count(rgb_size, pixels * 3, "rgb (height * width * 3)");
        if (body_ids) require_count(body_ids_size, pixels, "body_ids (height * width)");
        r.render(w, rgb, body_ids);
    });
}

}  // extern "C"
