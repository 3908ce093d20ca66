// Backend choice: explicit option, else SCP_GL, else EGL then OSMesa.
#include <cstdlib>
#include <string>

#include "common/error.h"
#include "render/gl_context.h"

namespace scp {

std::unique_ptr<GlContext> create_gl_context(scp_gl_backend requested) {
    if (requested == SCP_GL_AUTO) {
        const char* variable = std::getenv("SCP_GL");
        const std::string choice = variable ? variable : "";
        if (choice == "egl") requested = SCP_GL_EGL;
        else if (choice == "osmesa") requested = SCP_GL_OSMESA;
        else if (!choice.empty())
            fail(SCP_ERR_INVALID_ARGUMENT, "SCP_GL='" + choice + "': expected 'egl' or 'osmesa' (or unset)");
    }
    if (requested == SCP_GL_EGL) return create_egl_context();
    if (requested == SCP_GL_OSMESA) return create_osmesa_context();
    if (requested != SCP_GL_AUTO)
        fail(SCP_ERR_INVALID_ARGUMENT, "renderer backend " + std::to_string(static_cast<int>(requested)) +
                                           " is not SCP_GL_AUTO, SCP_GL_EGL or SCP_GL_OSMESA");
    std::string tried;
    try {
        return create_egl_context();
    } catch (const Error& error) {
        tried = error.what();
    }
    try {
        return create_osmesa_context();
    } catch (const Error& error) {
        fail(SCP_ERR_GL, "no OpenGL backend could start: " + tried + "; " + error.what());
    }
}

}  // namespace scp
