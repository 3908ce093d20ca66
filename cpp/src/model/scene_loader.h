// Reads a scene JSON file (schema: assets/scenes/README.md) into a SceneDesc; errors name file, line or field.
#pragma once

#include <string>

#include "model/model.h"

namespace scp {

SceneDesc load_scene(const std::string& path);

}  // namespace scp
