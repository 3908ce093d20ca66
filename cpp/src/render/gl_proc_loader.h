// The signature of a backend's GetProcAddress, kept apart from the GL headers (OSMesa's header brings the
// legacy GL/gl.h, which must not meet GL/glcorearb.h in one translation unit).
#pragma once

namespace scp {

using GlProcLoader = void* (*)(const char* name);

}  // namespace scp
