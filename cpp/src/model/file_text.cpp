#include "model/file_text.h"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace scp {

std::string read_text_file(const std::string& path, const std::string& what) {
    if (path.empty()) fail(SCP_ERR_INVALID_ARGUMENT, what + " path is empty");
    std::ifstream stream(path, std::ios::binary);
    if (!stream) fail(SCP_ERR_IO, "cannot open " + what + " file '" + path + "': " + std::strerror(errno));
    std::ostringstream contents;
    contents << stream.rdbuf();
    if (stream.bad()) fail(SCP_ERR_IO, "cannot read " + what + " file '" + path + "'");
    return contents.str();
}

}  // namespace scp
