#include "render/gl_api.h"

#include "common/error.h"

namespace scp {

void GlApi::load(GlProcLoader loader, const std::string& backend_name) {
#define SCP_GL_LOAD(type, name)                                                                  \
    name = reinterpret_cast<type>(loader("gl" #name));                                          \
    if (!name) fail(SCP_ERR_GL, backend_name + ": OpenGL function gl" #name " is not available");
    SCP_GL_FUNCTIONS(SCP_GL_LOAD)
#undef SCP_GL_LOAD
}

}  // namespace scp
