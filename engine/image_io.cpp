#include "image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "error.h"
#include "temp_file.h"

namespace raio {
namespace fs = std::filesystem;

namespace {

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}

// Writers OpenImageIO offers that cannot hold a render, refused by name with the reason.
// Checked on OpenImageIO 2.4.7: IFF's writer takes no scanlines (its write_scanline fails) and,
// written whole as tiles, a 37x23 image reads back as other pixels, so it gets no buffered
// fallback either. Every other writer takes scanlines in bands (tests/test_image_formats.cpp
// writes each one in bands and whole and compares), so no format needs the image buffered
// here; WebP, GIF, ICO and JPEG 2000 buffer it inside OpenImageIO (they encode at close).
struct Refused {
  const char* name;
  const char* why;
};
constexpr Refused kRefused[] = {
    {"null", "OpenImageIO's null format writes no file"},
    {"term", "OpenImageIO's term format draws on the terminal, it writes no file"},
    {"zfile", "a Zfile holds one depth channel, not a colour image"},
    {"iff", "OpenImageIO's IFF writer does not read back what it was given (small images come back wrong)"},
    // AddressSanitizer: 2.4.7's HeifOutput::write_scanline reads a scanline past the end of
    // the rows it is handed (a heap overflow in every HEIF write, found by the sanitizer job).
    {"heif", "OpenImageIO's HEIF writer reads past the pixels it is given"},
};

// The name users know a format by, for messages.
std::string display_name(const std::string& oiio_name) {
  static const std::pair<const char*, const char*> names[] = {
      {"png", "PNG"},   {"jpeg", "JPEG"}, {"tiff", "TIFF"}, {"bmp", "BMP"},   {"targa", "TGA"},
      {"pnm", "PPM"},   {"webp", "WebP"}, {"gif", "GIF"},   {"heif", "HEIF"}, {"ico", "ICO"},
      {"fits", "FITS"}, {"sgi", "SGI"},   {"dpx", "DPX"},   {"rla", "RLA"},   {"jpeg2000", "JPEG 2000"},
      {"hdr", "HDR"},   {"openexr", "EXR"}};
  for (const auto& [k, v] : names)
    if (oiio_name == k) return v;
  return oiio_name;
}

// OpenImageIO 2.4's PNM writer converts 16-bit samples to 8 bits and then writes those bytes
// as 16-bit ones (garbage); a fixed one writes a 1x1 image's samples back big-endian. Tested
// once per process on an in-memory file, so a fixed OpenImageIO gets 16-bit PPM at once.
bool pnm_writes_16_bits() {
  static const bool works = [] {
    auto out = OIIO::ImageOutput::create("probe.ppm");
    if (!out || !out->supports("ioproxy")) return false;
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput mem(bytes);
    OIIO::ImageSpec spec(1, 1, 3, OIIO::TypeDesc::UINT16);
    spec.attribute("oiio:BitsPerSample", 16);
    const std::uint16_t px[3] = {0x0102, 0x0304, 0x0506};
    const bool ok = out->set_ioproxy(&mem) && out->open("probe.ppm", spec) &&
                    out->write_image(OIIO::TypeDesc::UINT16, px) && out->close();
    out.reset();
    OIIO::geterror();  // nothing of the probe's stays in the error queue
    const unsigned char want[6] = {1, 2, 3, 4, 5, 6};
    return ok && bytes.size() >= 6 && std::equal(want, want + 6, bytes.end() - 6) &&
           std::string(bytes.begin(), bytes.end()).find("65535") != std::string::npos;
  }();
  return works;
}

// Formats that hold 16 bits per channel, written and read back by tests/test_image_formats.cpp.
bool holds_16_bits(const std::string& name) {
  return name == "png" || name == "tiff" || name == "sgi" || name == "dpx" || name == "rla" ||
         (name == "pnm" && pnm_writes_16_bits());
}

OIIO::TypeDesc pixel_type(ImageFormat::Pixel p) {
  switch (p) {
    case ImageFormat::Pixel::u8: return OIIO::TypeDesc::UINT8;
    case ImageFormat::Pixel::u16: return OIIO::TypeDesc::UINT16;
    case ImageFormat::Pixel::f16: return OIIO::TypeDesc::HALF;
    case ImageFormat::Pixel::f32: break;
  }
  return OIIO::TypeDesc::FLOAT;
}
}  // namespace

const std::vector<std::string>& aov_names() {
  static const std::vector<std::string> names = {"depth", "z", "normal", "albedo", "primid"};
  return names;
}

std::string aov_names_text() {
  std::string t;
  for (const auto& n : aov_names()) t += (t.empty() ? "" : ", ") + n;
  return t;
}

void check_writable_file(const fs::path& path) { probe_folder(path); }

void check_output_options(const OutputOptions& o) {
  if (o.bit_depth != 0 && o.bit_depth != 8 && o.bit_depth != 16 && o.bit_depth != 32)
    throw UsageError("--bit-depth", std::to_string(o.bit_depth) + " is not 8, 16 or 32");
  if (!o.exr_type.empty() && o.exr_type != "half" && o.exr_type != "float")
    throw UsageError("--exr-type", "'" + o.exr_type + "' is not half or float");
}

ImageFormat check_output_path(const fs::path& path, const std::vector<std::string>& aovs, const OutputOptions& o) {
  check_output_options(o);
  const std::string where = path.string();
  const std::string ext = lower_ext(path);
  static const char* const kSome = " (.png, .jpg, .tif, .ppm, .bmp, .tga, .webp, .exr, .hdr, ...)";
  if (ext.empty() || ext == ".") throw UsageError(where, std::string("no extension to choose the image format by") + kSome);
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(where);
  if (!out) {
    OIIO::geterror();  // OpenImageIO's own sentence repeats the path; ours is one line
    throw UsageError(where, "OpenImageIO has no writer for the '" + ext + "' format" + kSome);
  }
  ImageFormat f;
  f.name = out->format_name();
  for (const Refused& r : kRefused)
    if (f.name == r.name) throw UsageError(where, std::string("cannot hold the image: ") + r.why);
  if (out->supports("procedural")) throw UsageError(where, "cannot hold the image: OpenImageIO writes no file for it");
  if (f.name == "pnm" && ext != ".ppm" && ext != ".pnm")
    throw UsageError(where, "'" + ext + "' is a grey-level or bitmap PNM format: use .ppm for a colour image");
  const std::string kind = display_name(f.name);
  if (f.exr() || f.name == "hdr") {
    if (o.bit_depth)
      throw UsageError("--bit-depth", where + " is " + kind + ", linear radiance" +
                                          (f.exr() ? " (choose half or float with --exr-type)" : " in RGBE (no bit depth to choose)"));
    f.linear = true;
    f.pixel = o.exr_type == "half" && f.exr() ? ImageFormat::Pixel::f16 : ImageFormat::Pixel::f32;
  } else {
    f.linear = false;
    f.pixel = ImageFormat::Pixel::u8;
    if (o.bit_depth == 16) {
      if (f.name == "pnm" && !pnm_writes_16_bits())
        throw UsageError("--bit-depth", "16 bits per channel in " + where + ": OpenImageIO " + OIIO_VERSION_STRING +
                                            "'s PPM writer truncates them (use .png or .tif)");
      if (!holds_16_bits(f.name))
        throw UsageError("--bit-depth", "16 bits per channel in " + where + ": " + kind + " holds 8 (use .png, .tif" +
                                            (pnm_writes_16_bits() ? ", .ppm" : "") + " or .exr)");
      f.pixel = ImageFormat::Pixel::u16;
    } else if (o.bit_depth == 32) {
      if (f.name != "tiff")
        throw UsageError("--bit-depth", "32 (linear float) in " + where + ": only TIFF holds it (use .tif or .exr)");
      f.linear = true;
      f.pixel = ImageFormat::Pixel::f32;
    }
  }
  if (!o.exr_type.empty() && !f.exr())
    throw UsageError("--exr-type", where + " is " + kind + ", not EXR");
  if (o.alpha && !f.exr() && f.name != "png")
    throw UsageError("--alpha", where + " is " + kind + ": the alpha channel is written to .png and .exr outputs only");
  for (const auto& a : aovs) {
    if (std::find(aov_names().begin(), aov_names().end(), a) == aov_names().end())
      throw UsageError("--aov", "unknown AOV '" + a + "' (" + aov_names_text() + ")");
    if (!f.exr()) throw UsageError("--aov", where + " is " + kind + ": AOV channels need an .exr output");
  }
  check_writable_file(path);
  return f;
}

namespace {
double srgb_encode(double v) { return v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }
}  // namespace

unsigned char linear_to_srgb8(float v) {
  if (!(v > 0.0f)) return 0;  // also maps NaN to black
  if (v >= 1.0f) return 255;
  const float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  const float x = s * 255.0f;
  // Float's result is within a few ulps (under 1e-4 of a code); near a half that can pick the
  // wrong code (6 floats in 2^20 did), so there the encoding is redone in double.
  if (std::fabs(x - std::floor(x) - 0.5f) < 1e-3f) return static_cast<unsigned char>(std::lround(srgb_encode(v) * 255.0));
  return static_cast<unsigned char>(std::lround(x));
}

std::uint16_t linear_to_srgb16(float v) {
  if (!(v > 0.0f)) return 0;  // also maps NaN to black
  if (v >= 1.0f) return 65535;
  return static_cast<std::uint16_t>(std::lround(srgb_encode(v) * 65535.0));
}

struct ImageWriter::State {
  fs::path path;
  std::string where;
  ImageFormat fmt;
  std::uint32_t width = 0, height = 0;
  bool albedo = false, normal = false, depth = false, z = false, primid = false, alpha = false, aov = false;
  int channels = 3;
  std::unique_ptr<TempFile> temp;
  FILE* file = nullptr;  // the temporary's descriptor, for OIIO's IOProxy
  std::unique_ptr<OIIO::Filesystem::IOFile> proxy;
  std::unique_ptr<OIIO::ImageOutput> out;
  std::uint32_t band_rows = 1;
  // One band of rows x width x channels, in the type the file holds for display-referred
  // formats (sRGB-encoded here, so OIIO converts nothing) and as float for linear ones.
  std::vector<float> band_f;
  std::vector<std::uint16_t> band_u16;
  std::vector<unsigned char> band_u8;
  OIIO::ImageSpec spec;  // opened on the first pixels, so metadata can come first
  bool opened = false;
  std::uint64_t next = 0;      // pixels received
  std::uint32_t band_y = 0;    // first row of the band being filled
  std::uint32_t origin_y = 0;  // the data window's top row (EXR of a crop)
  bool finished = false;

  // Unfinished (an exception, a failed render, a throwing constructor): keep nothing on disk.
  ~State() {
    out.reset();
    proxy.reset();
    if (file) std::fclose(file);
    temp.reset();
  }

  [[noreturn]] void fail_oiio(const std::string& fallback) {
    std::string msg = out ? out->geterror() : std::string();
    if (msg.empty()) msg = OIIO::geterror();
    if (msg.empty()) msg = fallback;
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(where, msg);
  }

  void put(std::size_t at, const glm::vec3& c, const gpu::AovItem* a) {
    if (!fmt.linear) {
      // Alpha is coverage, not a colour: stored linearly, not sRGB-encoded.
      const std::size_t n = std::size_t(channels);
      if (fmt.pixel == ImageFormat::Pixel::u16) {
        std::uint16_t* p = &band_u16[at * n];
        for (int k = 0; k < 3; ++k) p[k] = linear_to_srgb16(c[k]);
        if (alpha) p[3] = std::uint16_t(std::lround(std::clamp(a->alpha, 0.0f, 1.0f) * 65535.0f));
      } else {
        unsigned char* p = &band_u8[at * n];
        for (int k = 0; k < 3; ++k) p[k] = linear_to_srgb8(c[k]);
        if (alpha) p[3] = static_cast<unsigned char>(std::lround(std::clamp(a->alpha, 0.0f, 1.0f) * 255.0f));
      }
      return;
    }
    float* p = &band_f[at * std::size_t(channels)];
    int k = 0;
    p[k++] = c.x;
    p[k++] = c.y;
    p[k++] = c.z;
    if (alpha) p[k++] = a->alpha;
    if (albedo) {
      p[k++] = a->albedo.x;
      p[k++] = a->albedo.y;
      p[k++] = a->albedo.z;
    }
    if (normal) {
      p[k++] = a->normal.x;
      p[k++] = a->normal.y;
      p[k++] = a->normal.z;
    }
    if (depth) p[k++] = a->depth;
    if (z) p[k++] = a->z;
    // Float, exact for ids below 2^24; -1 marks a miss.
    if (primid) p[k++] = a->primid == gpu::RAIO_NO_HIT ? -1.0f : float(a->primid);
  }

  void open() {
    if (opened) return;
    opened = true;
    if (!out->open(temp->path().string(), spec)) fail_oiio("cannot open the image for writing");
  }

  void flush_rows(std::uint32_t rows) {
    const void* data = band_f.data();
    OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
    if (!fmt.linear && fmt.pixel == ImageFormat::Pixel::u16) {
      data = band_u16.data();
      type = OIIO::TypeDesc::UINT16;
    } else if (!fmt.linear) {
      data = band_u8.data();
      type = OIIO::TypeDesc::UINT8;
    }
    // Scanlines are numbered in the data window's coordinates.
    const int y = int(origin_y + band_y);
    if (!out->write_scanlines(y, y + int(rows), 0, type, data)) fail_oiio("write failed");
    band_y += rows;
  }
};

ImageWriter::ImageWriter(const fs::path& path, std::uint32_t width, std::uint32_t height,
                         const std::vector<std::string>& aovs, const ImagePlacement& placement,
                         const OutputOptions& options)
    : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.path = path;
  s.where = path.string();
  s.fmt = check_output_path(path, aovs, options);
  s.width = width;
  s.height = height;
  auto has = [&](const char* a) { return std::find(aovs.begin(), aovs.end(), a) != aovs.end(); };
  s.albedo = has("albedo");
  s.normal = has("normal");
  s.depth = has("depth");
  s.z = has("z");
  s.primid = has("primid");
  s.alpha = options.alpha;
  s.aov = !aovs.empty() || s.alpha;

  std::vector<std::string> names = {"R", "G", "B"};
  if (s.alpha) names.push_back("A");
  if (s.albedo) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
  if (s.normal) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (s.depth) names.push_back("depth");
  if (s.z) names.push_back("Z");
  if (s.primid) names.push_back("primid");
  s.channels = int(names.size());
  s.spec = OIIO::ImageSpec(int(width), int(height), s.channels, pixel_type(s.fmt.pixel));
  OIIO::ImageSpec& spec = s.spec;
  spec.channelnames = names;
  if (s.alpha) {
    spec.alpha_channel = 3;
    // PNG's colour is unassociated already (FrameOutput divides it by alpha): OpenImageIO
    // must not divide again.
    if (s.fmt.name == "png") spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  spec.attribute("oiio:ColorSpace", s.fmt.linear ? "Linear" : "sRGB");
  if (s.fmt.pixel == ImageFormat::Pixel::u16) spec.attribute("oiio:BitsPerSample", 16);
  if (s.fmt.exr() && s.fmt.pixel == ImageFormat::Pixel::f16 && (s.depth || s.z || s.primid)) {
    // Half is for colours (radiance, albedo, normals): depth keeps float's range and
    // precision, and primid is exact only as float (half holds integers up to 2048).
    spec.channelformats.assign(std::size_t(s.channels), OIIO::TypeDesc::HALF);
    for (std::size_t c = 0; c < names.size(); ++c)
      if (names[c] == "depth" || names[c] == "Z" || names[c] == "primid") spec.channelformats[c] = OIIO::TypeDesc::FLOAT;
  }
  // Only EXR records where a crop lies (its data window in the display window); the other
  // formats hold the crop's pixels alone.
  if (s.fmt.exr() && placement.full_width) {
    if (std::uint64_t(placement.x) + width > placement.full_width ||
        std::uint64_t(placement.y) + height > placement.full_height)
      throw Error(s.where, "the data window lies outside the display window");
    spec.x = int(placement.x);
    spec.y = int(placement.y);
    spec.full_x = 0;
    spec.full_y = 0;
    spec.full_width = int(placement.full_width);
    spec.full_height = int(placement.full_height);
    s.origin_y = placement.y;
  }
  s.band_rows = std::uint32_t(std::clamp<std::size_t>(kBandPixels / std::max<std::uint32_t>(width, 1), 1, height));
  const std::size_t band = std::size_t(s.band_rows) * width * std::size_t(s.channels);
  if (s.fmt.linear)
    s.band_f.resize(band);
  else if (s.fmt.pixel == ImageFormat::Pixel::u16)
    s.band_u16.resize(band);
  else
    s.band_u8.resize(band);

  // The format comes from the target's extension; the bytes go to our exclusively created
  // temporary through an IOProxy, so OpenImageIO never opens a path (and follows no link).
  s.out = OIIO::ImageOutput::create(s.where);
  if (!s.out) throw Error(s.where, "OpenImageIO cannot write this format: " + OIIO::geterror());
  s.temp = std::make_unique<TempFile>(path, "tmp");
  // OpenImageIO 2.4.7's TIFF writer, given an IOProxy and any attribute, writes a directory
  // without its ImageLength field (the file does not open); it writes the temporary by name.
  if (s.out->supports("ioproxy") && s.fmt.name != "tiff") {
    s.file = ::fdopen(s.temp->fd(), "wb");
    if (!s.file) throw Error(s.where, "cannot write the temporary image");
    s.temp->release_fd();  // fclose() closes it now
    s.proxy = std::make_unique<OIIO::Filesystem::IOFile>(s.file, OIIO::Filesystem::IOProxy::Write);
    if (!s.out->set_ioproxy(s.proxy.get())) s.fail_oiio("cannot write through an IOProxy");
  } else {
    // A writer without IOProxy support (FITS, HEIF, ICO, RLA, SGI; TIFF, above) opens the
    // temporary itself; it is ours already.
    ::close(s.temp->release_fd());
  }
}

void ImageWriter::set_attribute(const std::string& name, const std::string& value) {
  if (s_->opened) throw Error(s_->where, "metadata '" + name + "' after the first pixels");
  s_->spec.attribute(name, value);
}
void ImageWriter::set_attribute(const std::string& name, float value) {
  if (s_->opened) throw Error(s_->where, "metadata '" + name + "' after the first pixels");
  s_->spec.attribute(name, value);
}
void ImageWriter::set_attribute(const std::string& name, int value) {
  if (s_->opened) throw Error(s_->where, "metadata '" + name + "' after the first pixels");
  s_->spec.attribute(name, value);
}
void ImageWriter::set_attribute(const std::string& name, const glm::mat4& m) {
  if (s_->opened) throw Error(s_->where, "metadata '" + name + "' after the first pixels");
  // glm is column-major: its 16 floats in memory are Imath's row-vector matrix (p * M).
  s_->spec.attribute(name, OIIO::TypeMatrix44, &m[0][0]);
}

ImageWriter::~ImageWriter() = default;

std::uint32_t ImageWriter::band_rows() const { return s_->band_rows; }

void ImageWriter::write(std::span<const glm::vec3> radiance, std::span<const gpu::AovItem> aov) {
  State& s = *s_;
  if (s.aov && aov.size() != radiance.size())
    throw Error(s.where, std::string(s.alpha ? "alpha" : "AOVs") + " requested but the render kept none");
  const std::uint64_t total = std::uint64_t(s.width) * s.height;
  if (s.next + radiance.size() > total) throw Error(s.where, "more pixels than the image holds");
  const std::size_t band_pixels = std::size_t(s.band_rows) * s.width;
  s.open();
  for (std::size_t i = 0; i < radiance.size(); ++i) {
    const std::size_t at = std::size_t(s.next - std::uint64_t(s.band_y) * s.width);
    s.put(at, radiance[i], s.aov ? &aov[i] : nullptr);
    ++s.next;
    if (at + 1 == band_pixels || s.next == total) {
      const std::uint32_t rows = std::uint32_t((at + 1 + s.width - 1) / s.width);
      s.flush_rows(rows);
    }
  }
}

void ImageWriter::finish() {
  State& s = *s_;
  if (s.next != std::uint64_t(s.width) * s.height)
    throw Error(s.where, "the image is incomplete (" + std::to_string(s.next) + " of " +
                             std::to_string(std::uint64_t(s.width) * s.height) + " pixels)");
  s.open();
  const bool ok = s.out->close();
  // Read even on success: a writer may report an encoding failure only here (see below).
  const std::string err = s.out->geterror();
  s.out.reset();
  s.proxy.reset();
  const bool closed = !s.file || std::fclose(s.file) == 0;
  s.file = nullptr;
  // Some writers report success for a file they could not encode (JPEG 2000 below its
  // smallest tile, OpenImageIO 2.4): a file that does not open as the image is no image.
  bool readable = ok && closed;
  if (readable) {
    auto in = OIIO::ImageInput::open(s.temp->path().string());
    readable = in && in->spec().width == int(s.width) && in->spec().height == int(s.height);
    if (!in) OIIO::geterror();
  }
  if (!readable) {
    s.temp->discard();
    std::string msg = !err.empty() ? err : ok && closed ? "OpenImageIO wrote a file it cannot read back" : "write failed";
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(s.where, msg);
  }
  s.temp->commit();
  s.finished = true;
}

void write_image(const fs::path& path, const RenderResult& r, const std::vector<std::string>& aovs,
                 std::uint32_t full_width, std::uint32_t full_height, const OutputOptions& options) {
  const ImagePlacement at{r.region.x, r.region.y, full_width, full_height};
  ImageWriter w(path, r.width, r.height, aovs, at, options);
  w.write(r.image, aovs.empty() && !options.alpha ? std::span<const gpu::AovItem>() : std::span<const gpu::AovItem>(r.aov));
  w.finish();
}

std::vector<float> read_image_rgb(const fs::path& path, int& width, int& height) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw Error(path.string(), "cannot open image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  width = spec.width;
  height = spec.height;
  const int nc = spec.nchannels;
  std::vector<float> all(std::size_t(width) * std::size_t(height) * std::size_t(nc));
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, all.data())) throw Error(path.string(), in->geterror());
  const bool srgb = spec.format == OIIO::TypeDesc::UINT8 || spec.format == OIIO::TypeDesc::UINT16;
  std::vector<float> rgb(std::size_t(width) * std::size_t(height) * 3);
  for (std::size_t i = 0; i < std::size_t(width) * std::size_t(height); ++i)
    for (int c = 0; c < 3; ++c) {
      float v = all[i * std::size_t(nc) + std::size_t(std::min(c, nc - 1))];
      if (srgb) v = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
      rgb[i * 3 + std::size_t(c)] = v;
    }
  return rgb;
}

}  // namespace raio
