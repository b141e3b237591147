// Image files through OpenImageIO: PNG as sRGB 8-bit, EXR as linear float with optional AOV
// channels. Written to a temporary file beside the target and renamed on success, so a failed
// or interrupted write never leaves a half-written image under the requested name.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "renderer.h"

namespace raio {

enum class ImageFormat { png, exr };

// Throws raio::Error(where = path) unless a file can be created at path: the folder exists, is
// writable (checked by creating and removing a probe file) and path is not a folder.
void check_writable_file(const std::filesystem::path& path);

// Throws raio::Error(where = path) for an unknown extension, a missing or unwritable folder,
// or AOVs requested for a format that cannot hold them. Run before rendering.
ImageFormat check_output_path(const std::filesystem::path& path, const std::vector<std::string>& aovs);

// aovs: any of depth, normal, albedo, primid (EXR only; checked by check_output_path).
void write_image(const std::filesystem::path& path, const RenderResult& result, const std::vector<std::string>& aovs);

// Linear radiance to an sRGB-encoded 8-bit value (clamped), the same transfer PNG output uses.
unsigned char linear_to_srgb8(float v);

// Reads any image OIIO reads as linear float RGB (sRGB PNGs are decoded); for tests and tools.
std::vector<float> read_image_rgb(const std::filesystem::path& path, int& width, int& height);

}  // namespace raio
