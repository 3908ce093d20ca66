// Whole-file reads for the loaders, with I/O errors that name the file and what it was for.
#pragma once

#include <string>

namespace scp {

std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace scp
