// OSMesa backend: Mesa's off-screen library, a software rasteriser with no display at all.
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <mutex>
#include <string>
#include <vector>

#include "common/error.h"
#include "render/gl_context.h"

namespace scp {
namespace {

struct OsmesaLibrary {
    void* handle = nullptr;
    OSMesaContext (*CreateContextAttribs)(const int*, OSMesaContext) = nullptr;
    void (*DestroyContext)(OSMesaContext) = nullptr;
    GLboolean (*MakeCurrent)(OSMesaContext, void*, GLenum, GLsizei, GLsizei) = nullptr;
    OSMESAproc (*GetProcAddress)(const char*) = nullptr;
    std::string error;
};

const OsmesaLibrary& osmesa_library() {
    static OsmesaLibrary library;
    static std::once_flag once;
    std::call_once(once, [] {
        for (const char* name : {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"}) {
            library.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
            if (library.handle) break;
        }
        if (!library.handle) {
            library.error = std::string("OSMesa: cannot load libOSMesa.so.8: ") + dlerror();
            return;
        }
        library.CreateContextAttribs = reinterpret_cast<decltype(library.CreateContextAttribs)>(
            dlsym(library.handle, "OSMesaCreateContextAttribs"));
        library.DestroyContext =
            reinterpret_cast<decltype(library.DestroyContext)>(dlsym(library.handle, "OSMesaDestroyContext"));
        library.MakeCurrent =
            reinterpret_cast<decltype(library.MakeCurrent)>(dlsym(library.handle, "OSMesaMakeCurrent"));
        library.GetProcAddress =
            reinterpret_cast<decltype(library.GetProcAddress)>(dlsym(library.handle, "OSMesaGetProcAddress"));
        if (!library.CreateContextAttribs || !library.DestroyContext || !library.MakeCurrent || !library.GetProcAddress)
            library.error = "OSMesa: libOSMesa lacks OSMesaCreateContextAttribs (Mesa >= 12 needed)";
    });
    return library;
}

void* osmesa_proc(const char* name) { return reinterpret_cast<void*>(osmesa_library().GetProcAddress(name)); }

class OsmesaContext : public GlContext {
public:
    explicit OsmesaContext(OSMesaContext context) : context_(context), pixel_{0, 0, 0, 0} {}
    ~OsmesaContext() override {
        release_current();
        osmesa_library().DestroyContext(context_);
    }
    void make_current() override {
        // The default framebuffer is a 1x1 dummy; drawing goes to the renderer's framebuffer object.
        if (!osmesa_library().MakeCurrent(context_, pixel_, GL_UNSIGNED_BYTE, 1, 1))
            fail(SCP_ERR_GL, "OSMesa: OSMesaMakeCurrent failed");
    }
    void release_current() override { osmesa_library().MakeCurrent(nullptr, nullptr, 0, 0, 0); }
    scp_gl_backend backend() const override { return SCP_GL_OSMESA; }
    GlProcLoader loader() const override { return &osmesa_proc; }
    std::string description() const override { return "OSMesa"; }

private:
    OSMesaContext context_;
    unsigned char pixel_[4];
};

}  // namespace

std::unique_ptr<GlContext> create_osmesa_context() {
    const OsmesaLibrary& osmesa = osmesa_library();
    if (!osmesa.error.empty()) fail(SCP_ERR_GL, osmesa.error);
    const int attributes[] = {OSMESA_FORMAT,        OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                              OSMESA_PROFILE,       OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                              OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    OSMesaContext context = osmesa.CreateContextAttribs(attributes, nullptr);
    if (!context) fail(SCP_ERR_GL, "OSMesa: OSMesaCreateContextAttribs(GL 3.3 core) failed");
    return std::make_unique<OsmesaContext>(context);
}

}  // namespace scp
