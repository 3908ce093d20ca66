// The C ABI: the only extern "C" code. Each entry point checks its arguments, runs the C++ engine inside a
// try/catch, and turns any failure into an scp_status plus a thread-local message. Nothing throws, aborts or
// exits across this boundary. This file: the library's version, the last error and the status names; the other
// sections are model_api.cpp, world_api.cpp, renderer_api.cpp, pool_api.cpp and envs_api.cpp.
#include "capi/internal.h"

namespace scp::capi {

std::string& last_error() {
    thread_local std::string message;
    return message;
}

}  // namespace scp::capi

using namespace scp::capi;

namespace {

constexpr const char* kVersion = SCPCORE_VERSION;  // CMakeLists.txt project(VERSION)

}  // namespace

extern "C" {

const char* scp_version(void) { return kVersion; }

const char* scp_last_error(void) { return last_error().c_str(); }

const char* scp_status_name(scp_status status) {
    switch (status) {
        case SCP_OK: return "SCP_OK";
        case SCP_ERR_INVALID_ARGUMENT: return "SCP_ERR_INVALID_ARGUMENT";
        case SCP_ERR_IO: return "SCP_ERR_IO";
        case SCP_ERR_PARSE: return "SCP_ERR_PARSE";
        case SCP_ERR_GL: return "SCP_ERR_GL";
        case SCP_ERR_STATE: return "SCP_ERR_STATE";
        case SCP_ERR_OUT_OF_MEMORY: return "SCP_ERR_OUT_OF_MEMORY";
        case SCP_ERR_INTERNAL: return "SCP_ERR_INTERNAL";
    }
    return "SCP_ERR_UNKNOWN";
}
}  // extern "C"
