// Diffuse textures for meshes and scene parts, decoded with stb_image (PNG, JPEG, BMP, TGA, ...; the decoder
// pybullet uses) into RGBA rows bottom-up.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "model/model.h"

namespace scp {

// Throws Error(SCP_ERR_IO) for a file that cannot be read, Error(SCP_ERR_PARSE) for one that is not an image.
std::shared_ptr<const Texture> load_texture(const std::string& path);
// An image file's bytes held in memory (a texture embedded in a mesh file); source names it in messages.
std::shared_ptr<const Texture> decode_texture(const uint8_t* bytes, size_t size, const std::string& source);

// Loads each file once: the scene's parts share their textures.
class TextureCache {
public:
    std::shared_ptr<const Texture> get(const std::string& path);

private:
    std::map<std::string, std::shared_ptr<const Texture>> loaded_;
};

}  // namespace scp
