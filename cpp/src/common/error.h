// Internal error type: thrown inside the engine, turned into scp_status + message at the C boundary.
#pragma once

#include <stdexcept>
#include <string>

#include "scpcore/scpcore.h"

namespace scp {

class Error : public std::runtime_error {
public:
    Error(scp_status status, const std::string& message) : std::runtime_error(message), status_(status) {}
    scp_status status() const { return status_; }

private:
    scp_status status_;
};

[[noreturn]] inline void fail(scp_status status, const std::string& message) { throw Error(status, message); }

}  // namespace scp
