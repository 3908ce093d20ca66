#include "model/texture_loader.h"

#include <stb_image.h>

#include <cstring>
#include <filesystem>
#include <limits>

#include "common/error.h"
#include "model/file_text.h"

namespace scp {
namespace {

// Big enough for any texture a robot or room uses; a larger one is more likely a mistake than a need.
constexpr int kMaxTextureEdge = 8192;
constexpr std::uintmax_t kMaxTextureFileBytes = 256u << 20;

std::shared_ptr<const Texture> from_stb(stbi_uc* pixels, int width, int height, const std::string& source) {
    if (!pixels) fail(SCP_ERR_PARSE, "texture '" + source + "': not an image stb_image reads (" +
                                         std::string(stbi_failure_reason() ? stbi_failure_reason() : "?") + ")");
    auto texture = std::make_shared<Texture>();
    texture->source = source;
    texture->width = width;
    texture->height = height;
    const size_t row = static_cast<size_t>(width) * 4;
    texture->rgba.resize(row * static_cast<size_t>(height));
    // stb_image gives the top row first; GL textures start at the bottom row.
    for (int y = 0; y < height; ++y)
        std::memcpy(texture->rgba.data() + static_cast<size_t>(height - 1 - y) * row, pixels + static_cast<size_t>(y) * row,
                    row);
    stbi_image_free(pixels);
    if (width < 1 || height < 1 || width > kMaxTextureEdge || height > kMaxTextureEdge)
        fail(SCP_ERR_PARSE, "texture '" + source + "': " + std::to_string(width) + " x " + std::to_string(height) +
                                " pixels; each edge must lie in [1, " + std::to_string(kMaxTextureEdge) + "]");
    return texture;
}

}  // namespace

std::shared_ptr<const Texture> load_texture(const std::string& path) {
    std::error_code ignored;
    if (!std::filesystem::is_regular_file(path, ignored))  // not a device or a folder, which could never end
        fail(SCP_ERR_IO, "texture '" + path + "' is not a file");
    const auto size = std::filesystem::file_size(path, ignored);
    if (ignored || size > kMaxTextureFileBytes)
        fail(SCP_ERR_IO, "texture '" + path + "': larger than " + std::to_string(kMaxTextureFileBytes >> 20) + " MiB");
    const std::string bytes = read_text_file(path, "texture");
    return decode_texture(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), path);
}

std::shared_ptr<const Texture> decode_texture(const uint8_t* bytes, size_t size, const std::string& source) {
    if (size == 0 || size > static_cast<size_t>(std::numeric_limits<int>::max()))
        fail(SCP_ERR_PARSE, "texture '" + source + "': empty or too large");
    int width = 0, height = 0, channels = 0;
    stbi_uc* pixels = stbi_load_from_memory(bytes, static_cast<int>(size), &width, &height, &channels, 4);
    return from_stb(pixels, width, height, source);
}

std::shared_ptr<const Texture> TextureCache::get(const std::string& path) {
    auto found = loaded_.find(path);
    if (found != loaded_.end()) return found->second;
    return loaded_[path] = load_texture(path);
}

}  // namespace scp
