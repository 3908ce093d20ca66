// EGL backend: Mesa's surfaceless platform on CPU machines, EGL devices (NVIDIA) on GPU machines. No window
// system, no surface: the renderer draws into its own framebuffer object.
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <dlfcn.h>

#include <mutex>
#include <string>
#include <vector>

#include "common/error.h"
#include "render/gl_context.h"

namespace scp {
namespace {

struct EglLibrary {
    void* handle = nullptr;
    PFNEGLGETPROCADDRESSPROC GetProcAddress = nullptr;
    PFNEGLGETERRORPROC GetError = nullptr;
    PFNEGLINITIALIZEPROC Initialize = nullptr;
    PFNEGLBINDAPIPROC BindAPI = nullptr;
    PFNEGLCHOOSECONFIGPROC ChooseConfig = nullptr;
    PFNEGLCREATECONTEXTPROC CreateContext = nullptr;
    PFNEGLMAKECURRENTPROC MakeCurrent = nullptr;
    PFNEGLDESTROYCONTEXTPROC DestroyContext = nullptr;
    PFNEGLQUERYSTRINGPROC QueryString = nullptr;
    PFNEGLGETPLATFORMDISPLAYEXTPROC GetPlatformDisplayEXT = nullptr;
    PFNEGLQUERYDEVICESEXTPROC QueryDevicesEXT = nullptr;
    std::string error;
};

// Opened once per process and never closed: EGL displays are process-wide and shared by all renderers.
const EglLibrary& egl_library() {
    static EglLibrary library;
    static std::once_flag once;
    std::call_once(once, [] {
        for (const char* name : {"libEGL.so.1", "libEGL.so"}) {
            library.handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
            if (library.handle) break;
        }
        if (!library.handle) {
            library.error = std::string("cannot load libEGL.so.1: ") + dlerror();
            return;
        }
        auto symbol = [](const char* name) { return dlsym(library.handle, name); };
        library.GetProcAddress = reinterpret_cast<PFNEGLGETPROCADDRESSPROC>(symbol("eglGetProcAddress"));
        library.GetError = reinterpret_cast<PFNEGLGETERRORPROC>(symbol("eglGetError"));
        library.Initialize = reinterpret_cast<PFNEGLINITIALIZEPROC>(symbol("eglInitialize"));
        library.BindAPI = reinterpret_cast<PFNEGLBINDAPIPROC>(symbol("eglBindAPI"));
        library.ChooseConfig = reinterpret_cast<PFNEGLCHOOSECONFIGPROC>(symbol("eglChooseConfig"));
        library.CreateContext = reinterpret_cast<PFNEGLCREATECONTEXTPROC>(symbol("eglCreateContext"));
        library.MakeCurrent = reinterpret_cast<PFNEGLMAKECURRENTPROC>(symbol("eglMakeCurrent"));
        library.DestroyContext = reinterpret_cast<PFNEGLDESTROYCONTEXTPROC>(symbol("eglDestroyContext"));
        library.QueryString = reinterpret_cast<PFNEGLQUERYSTRINGPROC>(symbol("eglQueryString"));
        if (!library.GetProcAddress || !library.GetError || !library.Initialize || !library.BindAPI ||
            !library.ChooseConfig || !library.CreateContext || !library.MakeCurrent || !library.DestroyContext ||
            !library.QueryString) {
            library.error = "libEGL.so.1 lacks core EGL 1.4 functions";
            return;
        }
        library.GetPlatformDisplayEXT = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            library.GetProcAddress("eglGetPlatformDisplayEXT"));
        library.QueryDevicesEXT =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(library.GetProcAddress("eglQueryDevicesEXT"));
        if (!library.GetPlatformDisplayEXT) library.error = "EGL has no eglGetPlatformDisplayEXT";
    });
    return library;
}

void* egl_proc(const char* name) {
    return reinterpret_cast<void*>(egl_library().GetProcAddress(name));
}

class EglContext : public GlContext {
public:
    EglContext(EGLDisplay display, EGLContext context, std::string description)
        : display_(display), context_(context), description_(std::move(description)) {}
    ~EglContext() override {
        const EglLibrary& egl = egl_library();
        egl.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        egl.DestroyContext(display_, context_);
    }
    void make_current() override {
        const EglLibrary& egl = egl_library();
        if (!egl.MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            fail(SCP_ERR_GL, "EGL: eglMakeCurrent failed (error 0x" + hex(egl.GetError()) + ")");
    }
    void release_current() override {
        egl_library().MakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    }
    scp_gl_backend backend() const override { return SCP_GL_EGL; }
    GlProcLoader loader() const override { return &egl_proc; }
    std::string description() const override { return description_; }

    static std::string hex(EGLint value) {
        char text[16];
        std::snprintf(text, sizeof text, "%04x", static_cast<unsigned>(value));
        return text;
    }

private:
    EGLDisplay display_;
    EGLContext context_;
    std::string description_;
};

// Creates a GL 3.3 core context on an initialised display, or returns null with the reason in why.
EGLContext context_on(EGLDisplay display, std::string& why) {
    const EglLibrary& egl = egl_library();
    EGLint major = 0, minor = 0;
    if (!egl.Initialize(display, &major, &minor)) {
        why = "eglInitialize failed (0x" + EglContext::hex(egl.GetError()) + ")";
        return EGL_NO_CONTEXT;
    }
    const char* extensions = egl.QueryString(display, EGL_EXTENSIONS);
    if (!extensions || std::string(extensions).find("EGL_KHR_surfaceless_context") == std::string::npos) {
        why = "display lacks EGL_KHR_surfaceless_context";
        return EGL_NO_CONTEXT;
    }
    if (!egl.BindAPI(EGL_OPENGL_API)) {
        why = "eglBindAPI(EGL_OPENGL_API) failed";
        return EGL_NO_CONTEXT;
    }
    const EGLint config_attributes[] = {EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!egl.ChooseConfig(display, config_attributes, &config, 1, &count) || count < 1) {
        why = "no EGL config with EGL_OPENGL_BIT";
        return EGL_NO_CONTEXT;
    }
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                         EGL_NONE};
    EGLContext context = egl.CreateContext(display, config, EGL_NO_CONTEXT, context_attributes);
    if (context == EGL_NO_CONTEXT) why = "eglCreateContext(GL 3.3 core) failed (0x" + EglContext::hex(egl.GetError()) + ")";
    return context;
}

}  // namespace

std::unique_ptr<GlContext> create_egl_context() {
    const EglLibrary& egl = egl_library();
    if (!egl.error.empty()) fail(SCP_ERR_GL, egl.error);
    std::vector<std::string> tried;

    EGLDisplay surfaceless = egl.GetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (surfaceless != EGL_NO_DISPLAY) {
        std::string why;
        EGLContext context = context_on(surfaceless, why);
        if (context != EGL_NO_CONTEXT) return std::make_unique<EglContext>(surfaceless, context, "EGL surfaceless");
        tried.push_back("surfaceless: " + why);
    } else {
        tried.push_back("surfaceless: no EGL_PLATFORM_SURFACELESS_MESA display");
    }

    if (egl.QueryDevicesEXT) {
        EGLDeviceEXT devices[16];
        EGLint count = 0;
        if (egl.QueryDevicesEXT(16, devices, &count)) {
            for (EGLint d = 0; d < count; ++d) {
                EGLDisplay display = egl.GetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[d], nullptr);
                if (display == EGL_NO_DISPLAY) continue;
                std::string why;
                EGLContext context = context_on(display, why);
                if (context != EGL_NO_CONTEXT)
                    return std::make_unique<EglContext>(display, context, "EGL device " + std::to_string(d));
                tried.push_back("device " + std::to_string(d) + ": " + why);
            }
        } else {
            tried.push_back("eglQueryDevicesEXT failed");
        }
    } else {
        tried.push_back("no EGL_EXT_device_enumeration");
    }
    std::string message = "EGL: no OpenGL 3.3 core context could be created (tried ";
    for (size_t i = 0; i < tried.size(); ++i) message += (i ? "; " : "") + tried[i];
    fail(SCP_ERR_GL, message + ")");
}

}  // namespace scp
