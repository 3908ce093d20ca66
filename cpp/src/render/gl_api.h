// The OpenGL 3.3 core entry points the renderer uses, loaded at run time through the context backend's
// GetProcAddress (eglGetProcAddress or OSMesaGetProcAddress), so one renderer source serves both backends and
// the library does not link against any GL library.
#pragma once

#include <GL/glcorearb.h>

#include <string>

#include "render/gl_proc_loader.h"

namespace scp {

#define SCP_GL_FUNCTIONS(X)                                                                                 \
    X(PFNGLGETSTRINGPROC, GetString)                                                                        \
    X(PFNGLGETERRORPROC, GetError)                                                                          \
    X(PFNGLVIEWPORTPROC, Viewport)                                                                          \
    X(PFNGLENABLEPROC, Enable)                                                                              \
    X(PFNGLDISABLEPROC, Disable)                                                                            \
    X(PFNGLDEPTHFUNCPROC, DepthFunc)                                                                        \
    X(PFNGLCLEARPROC, Clear)                                                                                \
    X(PFNGLCLEARBUFFERFVPROC, ClearBufferfv)                                                                \
    X(PFNGLCLEARBUFFERIVPROC, ClearBufferiv)                                                                \
    X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                                                            \
    X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                                                            \
    X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)                                                      \
    X(PFNGLGENBUFFERSPROC, GenBuffers)                                                                      \
    X(PFNGLBINDBUFFERPROC, BindBuffer)                                                                      \
    X(PFNGLBUFFERDATAPROC, BufferData)                                                                      \
    X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                                                                \
    X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)                                                    \
    X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)                                            \
    X(PFNGLCREATESHADERPROC, CreateShader)                                                                  \
    X(PFNGLSHADERSOURCEPROC, ShaderSource)                                                                  \
    X(PFNGLCOMPILESHADERPROC, CompileShader)                                                                \
    X(PFNGLGETSHADERIVPROC, GetShaderiv)                                                                    \
    X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                                                          \
    X(PFNGLDELETESHADERPROC, DeleteShader)                                                                  \
    X(PFNGLCREATEPROGRAMPROC, CreateProgram)                                                                \
    X(PFNGLATTACHSHADERPROC, AttachShader)                                                                  \
    X(PFNGLLINKPROGRAMPROC, LinkProgram)                                                                    \
    X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                                                                  \
    X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                                                        \
    X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                                                                \
    X(PFNGLUSEPROGRAMPROC, UseProgram)                                                                      \
    X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)                                                      \
    X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)                                                          \
    X(PFNGLUNIFORMMATRIX3FVPROC, UniformMatrix3fv)                                                          \
    X(PFNGLUNIFORM3FVPROC, Uniform3fv)                                                                      \
    X(PFNGLUNIFORM1IPROC, Uniform1i)                                                                        \
    X(PFNGLUNIFORM1FPROC, Uniform1f)                                                                        \
    X(PFNGLGENFRAMEBUFFERSPROC, GenFramebuffers)                                                            \
    X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                                                            \
    X(PFNGLDELETEFRAMEBUFFERSPROC, DeleteFramebuffers)                                                      \
    X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, FramebufferRenderbuffer)                                            \
    X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, CheckFramebufferStatus)                                              \
    X(PFNGLGENRENDERBUFFERSPROC, GenRenderbuffers)                                                          \
    X(PFNGLBINDRENDERBUFFERPROC, BindRenderbuffer)                                                          \
    X(PFNGLRENDERBUFFERSTORAGEPROC, RenderbufferStorage)                                                    \
    X(PFNGLDELETERENDERBUFFERSPROC, DeleteRenderbuffers)                                                    \
    X(PFNGLDRAWBUFFERSPROC, DrawBuffers)                                                                    \
    X(PFNGLREADBUFFERPROC, ReadBuffer)                                                                      \
    X(PFNGLREADPIXELSPROC, ReadPixels)                                                                      \
    X(PFNGLPIXELSTOREIPROC, PixelStorei)                                                                    \
    X(PFNGLDRAWELEMENTSPROC, DrawElements)                                                                  \
    X(PFNGLFINISHPROC, Finish)                                                                              \
    X(PFNGLGENTEXTURESPROC, GenTextures)                                                                    \
    X(PFNGLBINDTEXTUREPROC, BindTexture)                                                                    \
    X(PFNGLDELETETEXTURESPROC, DeleteTextures)                                                              \
    X(PFNGLTEXIMAGE2DPROC, TexImage2D)                                                                      \
    X(PFNGLTEXPARAMETERIPROC, TexParameteri)                                                                \
    X(PFNGLGENERATEMIPMAPPROC, GenerateMipmap)                                                              \
    X(PFNGLACTIVETEXTUREPROC, ActiveTexture)

struct GlApi {
#define SCP_GL_DECLARE(type, name) type name = nullptr;
    SCP_GL_FUNCTIONS(SCP_GL_DECLARE)
#undef SCP_GL_DECLARE

    // Loads every entry point; throws scp::Error(SCP_ERR_GL) naming the first one missing.
    void load(GlProcLoader loader, const std::string& backend_name);
};

}  // namespace scp
