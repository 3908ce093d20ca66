// An off-screen OpenGL 3.3 core context. Two backends, chosen at run time: EGL (surfaceless Mesa, or a GPU
// device through EGL_EXT_platform_device) and OSMesa. Their libraries are opened with dlopen, so a machine
// without one still loads scpcore and gets a clear error naming what was tried.
#pragma once

#include <memory>
#include <string>

#include "render/gl_proc_loader.h"
#include "scpcore/scpcore.h"

namespace scp {

class GlContext {
public:
    virtual ~GlContext() = default;
    virtual void make_current() = 0;
    virtual void release_current() = 0;
    virtual scp_gl_backend backend() const = 0;
    virtual GlProcLoader loader() const = 0;
    virtual std::string description() const = 0;  // e.g. "EGL surfaceless (Mesa)"
};

std::unique_ptr<GlContext> create_egl_context();
std::unique_ptr<GlContext> create_osmesa_context();

// SCP_GL_AUTO: the SCP_GL environment variable (egl|osmesa) if set, else EGL, then OSMesa. Throws
// scp::Error(SCP_ERR_GL) listing every backend tried and why it failed.
std::unique_ptr<GlContext> create_gl_context(scp_gl_backend requested);

}  // namespace scp
