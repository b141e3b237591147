// Image files through OpenImageIO, any format it writes, chosen by the extension: display-
// referred formats (PNG, JPEG, TIFF, PPM, BMP, TGA, WebP, ...) hold sRGB-encoded 8- or 16-bit
// values, linear ones (EXR half or float with optional AOV channels, HDR's RGBE, 32-bit float
// TIFF) hold radiance. Written to a TempFile beside the target (engine/temp_file.h) and renamed on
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

// How an output file holds its pixels: decided by check_output_path from the extension and
// the OutputOptions.
struct ImageFormat {
  enum class Pixel { u8, u16, f16, f32 };
  std::string name = "openexr";  // OpenImageIO's format name: png, openexr, tiff, jpeg, hdr, ...
  Pixel pixel = Pixel::f32;      // what each colour channel is stored as (hdr: RGBE, from f32)
  bool linear = true;            // linear radiance; else display transform and sRGB encoding
  bool exr() const { return name == "openexr"; }
};

// --bit-depth and --exr-type as given (0 / empty: the format's default).
struct OutputOptions {
  int bit_depth = 0;     // 8, 16 or 32 (32: TIFF only, linear float)
  std::string exr_type;  // half or float (EXR only)
  bool alpha = false;    // --alpha: coverage as the A channel (PNG and EXR only)
};

// The AOV names --aov and the Python module's aov= take, and each one's EXR channels:
// depth (distance along the camera ray) is "depth", z (camera-space depth) is "Z" as
// compositors read it, normal N.X/N.Y/N.Z, albedo albedo.R/G/B, primid "primid" (docs/aov.md).
const std::vector<std::string>& aov_names();
// "depth, z, normal, albedo, primid", for messages and --help.
std::string aov_names_text();

// Throws UsageError("--bit-depth" / "--exr-type") for a value neither option takes, whatever
// the file: for --crops-from-stdin, whose outputs arrive later.
void check_output_options(const OutputOptions& options);

// Throws raio::Error(where = path) unless a file can be created at path: the folder exists, is
// a folder, is writable (checked by creating and removing a probe file) and path is not a folder.
void check_writable_file(const std::filesystem::path& path);

// Throws UsageError for an extension OpenImageIO cannot write, an option the format cannot
// honour (--bit-depth 16 on JPEG, --bit-depth on EXR or HDR, --exr-type on anything but EXR)
// AOVs on anything but EXR or --alpha on anything but PNG and EXR, each naming the option (or the file) and the file; Error for a
// missing or unwritable folder. Run before rendering.
ImageFormat check_output_path(const std::filesystem::path& path, const std::vector<std::string>& aovs,
                              const OutputOptions& options = {});

// Where an image's pixels lie in a bigger one (a crop of a frame): EXR records it as the data
// window inside the full display window, so oiiotool and Nuke place the crop; the other formats
// hold the crop's pixels alone. full_width 0: the image is the whole frame.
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
  // aovs: any of aov_names() (EXR only; checked by check_output_path). options.alpha adds the
  // A channel: EXR's colour stays as rendered (premultiplied: a miss adds only the background,
  // black by default), PNG's is given unassociated (frame_output.cpp divides by alpha).
  // Display-referred formats get the radiance sRGB-encoded as it is (apply the display
  // transform first: apps/raio/frame_output.h).
  ImageWriter(const std::filesystem::path& path, std::uint32_t width, std::uint32_t height,
              const std::vector<std::string>& aovs, const ImagePlacement& placement = {},
              const OutputOptions& options = {});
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
                 std::uint32_t full_width = 0, std::uint32_t full_height = 0, const OutputOptions& options = {});

// Linear radiance to sRGB-encoded 8- and 16-bit codes (clamped; NaN is 0), the transfer
// display-referred outputs use: the exact encoding, rounded to the nearest code (float's pow
// alone is off by an ulp or two, which picks the wrong code near a half).
unsigned char linear_to_srgb8(float v);
std::uint16_t linear_to_srgb16(float v);

// Reads any image OIIO reads as linear float RGB (integer files are decoded from sRGB); for
// tests and tools.
std::vector<float> read_image_rgb(const std::filesystem::path& path, int& width, int& height);

}  // namespace raio
