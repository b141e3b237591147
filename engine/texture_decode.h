// Image decoding for textures and environments through OpenImageIO. Texture images come from
// memory (a GLB buffer view, a data URI, or a file the loader has already checked and read),
// never from a path of the file's choosing; their declared size is checked against
// kMaxTextureSide / kMaxTexturePixels from the header, before any pixel is allocated.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "texture_pool.h"

namespace raio {

// PNG or JPEG bytes to straight-alpha RGBA8 (grey expands to RGB, a missing alpha is 255,
// 16-bit channels are rounded to 8). False with a reason ("not a PNG or JPEG image", "declares
// 100000x100000 texels, more than ...", OIIO's error) when it cannot.
bool decode_texture_image(std::span<const unsigned char> bytes, Rgba8Image& out, std::string& why);

// The image format its first bytes say ("png", "jpeg", "ktx2", "webp"), or "" if none of them.
std::string sniff_image_format(std::span<const unsigned char> bytes);

// An equirectangular environment (EXR, HDR, or any format OIIO reads) as linear float RGB.
// Throws raio::Error(where = path) when it cannot be read or is too large.
std::vector<float> read_environment(const std::filesystem::path& path, std::uint32_t& width, std::uint32_t& height);
// read_environment's first check alone, for front ends that fail cheap mistakes before loading
// a scene: Error(path, "environment file not found") unless path is a regular file.
void check_environment_file(const std::filesystem::path& path);

}  // namespace raio
