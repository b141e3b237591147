// Image files through OpenImageIO: PNG as sRGB 8-bit, EXR as linear float with optional AOV
// channels. Written to a TempFile beside the target (engine/temp_file.h) and renamed on
// success, so a failed or interrupted write never leaves a half-written image under the
// requested name, nor a temporary behind. Written in bands of scanlines as the pixels arrive,
// so the memory an image costs grows with a band, not with width x height.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "renderer.h"

namespace raio {

enum class ImageFormat { png, exr };

// Throws raio::Error(where = path) unless a file can be created at path: the folder exists, is
// a folder, is writable (checked by creating and removing a probe file) and path is not a folder.
void check_writable_file(const std::filesystem::path& path);

// Throws raio::Error(where = path) for an unknown extension, a missing or unwritable folder,
// or AOVs requested for a format that cannot hold them. Run before rendering.
ImageFormat check_output_path(const std::filesystem::path& path, const std::vector<std::string>& aovs);

// Where an image's pixels lie in a bigger one (a crop of a frame): EXR records it as the data
// window inside the full display window, so oiiotool and Nuke place the crop; PNG cannot, and
// holds the crop's pixels alone. full_width 0: the image is the whole frame.
struct ImagePlacement {
  std::uint32_t x = 0, y = 0;
  std::uint32_t full_width = 0, full_height = 0;
};

// An image written while it renders. Pixels arrive in row-major order from the top, any
// number at a time (a render tile need not end on a row); each completed band of rows goes to
// the file. finish() renames the complete file onto path; an ImageWriter destroyed before
// that removes its temporary. Throws raio::Error(where = path).
class ImageWriter {
 public:
  // aovs: any of depth, normal, albedo, primid (EXR only; checked by check_output_path).
  ImageWriter(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height,
              const std::vector<std::string>& aovs, const ImagePlacement& placement = {});
  ~ImageWriter();
  ImageWriter(const ImageWriter&) = delete;
  ImageWriter& operator=(const ImageWriter&) = delete;

  // Metadata of the file (EXR header attributes, PNG text), before the first write().
  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, float value);
  void set_attribute(const std::string& name, int value);
  void set_attribute(const std::string& name, const glm::mat4& m);  // EXR m44f
  // The next radiance.size() pixels; aov holds as many, or is empty when no AOV was asked for.
  void write(std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov);
  void finish();
  // Rows per band: at most kBandPixels pixels, at least one row.
  std::uint32_t band_rows() const;
  static constexpr std::size_t kBandPixels = std::size_t{1} << 16;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// The whole image at once (through an ImageWriter). A result of a crop (result.region) is
// placed in a full_width x full_height frame when those are given.
void write_image(const std::filesystem::path& path, const RenderResult& result, const std::vector<std::string>& aovs,
                 std::uint32_t full_width = 0, std::uint32_t full_height = 0);

// Linear radiance to an sRGB-encoded 8-bit value (clamped), the same transfer PNG output uses.
unsigned char linear_to_srgb8(float v);

// Reads any image OIIO reads as linear float RGB (sRGB PNGs are decoded); for tests and tools.
std::vector<float> read_image_rgb(const std::filesystem::path& path, int& width, int& height);

}  // namespace raio
