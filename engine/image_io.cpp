#include "image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "error.h"
#include "temp_file.h"

namespace raio {
namespace fs = std::filesystem;

namespace {
const std::vector<std::string> kAovNames = {"depth", "normal", "albedo", "primid"};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e;
}
}  // namespace

void check_writable_file(const fs::path& path) { probe_folder(path); }

ImageFormat check_output_path(const fs::path& path, const std::vector<std::string>& aovs) {
  const std::string where = path.string();
  const std::string ext = lower_ext(path);
  ImageFormat fmt;
  if (ext == ".png")
    fmt = ImageFormat::png;
  else if (ext == ".exr")
    fmt = ImageFormat::exr;
  else
    throw UsageError(where, "unsupported output format '" + ext + "' (use .png or .exr)");
  for (const auto& a : aovs) {
    if (std::find(kAovNames.begin(), kAovNames.end(), a) == kAovNames.end())
      throw UsageError("--aov", "unknown AOV '" + a + "' (depth, normal, albedo, primid)");
    if (fmt != ImageFormat::exr) throw UsageError(where, "AOV channels need an .exr output");
  }
  check_writable_file(path);
  return fmt;
}

unsigned char linear_to_srgb8(float v) {
  if (!(v > 0.0f)) return 0;  // also maps NaN to black
  if (v >= 1.0f) return 255;
  float s = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  return static_cast<unsigned char>(std::lround(s * 255.0f));
}

struct ImageWriter::State {
  fs::path path;
  std::string where;
  ImageFormat fmt = ImageFormat::png;
  std::uint32_t width = 0, height = 0;
  bool albedo = false, normal = false, depth = false, primid = false, aov = false;
  int channels = 3;
  std::unique_ptr<TempFile> temp;
  FILE* file = nullptr;  // the temporary's descriptor, for OIIO's IOProxy
  std::unique_ptr<OIIO::Filesystem::IOFile> proxy;
  std::unique_ptr<OIIO::ImageOutput> out;
  std::uint32_t band_rows = 1;
  std::vector<float> band_f;          // EXR: band_rows x width x channels
  std::vector<unsigned char> band_u;  // PNG
  OIIO::ImageSpec spec;               // opened on the first pixels, so metadata can come first
  bool opened = false;
  std::uint64_t next = 0;             // pixels received
  std::uint32_t band_y = 0;           // first row of the band being filled
  std::uint32_t origin_y = 0;         // the data window's top row (EXR of a crop)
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
    if (fmt == ImageFormat::png) {
      unsigned char* p = &band_u[at * 3];
      for (int k = 0; k < 3; ++k) p[k] = linear_to_srgb8(c[k]);
      return;
    }
    float* p = &band_f[at * std::size_t(channels)];
    int k = 0;
    p[k++] = c.x;
    p[k++] = c.y;
    p[k++] = c.z;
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
    // Float, exact for ids below 2^24; -1 marks a miss.
    if (primid) p[k++] = a->primid == gpu::RAIO_NO_HIT ? -1.0f : float(a->primid);
  }

  void open() {
    if (opened) return;
    opened = true;
    if (!out->open(temp->path().string(), spec)) fail_oiio("cannot open the image for writing");
  }

  void flush_rows(std::uint32_t rows) {
    const void* data = fmt == ImageFormat::png ? static_cast<const void*>(band_u.data()) : band_f.data();
    const OIIO::TypeDesc type = fmt == ImageFormat::png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT;
    // Scanlines are numbered in the data window's coordinates.
    const int y = int(origin_y + band_y);
    if (!out->write_scanlines(y, y + int(rows), 0, type, data)) fail_oiio("write failed");
    band_y += rows;
  }
};

ImageWriter::ImageWriter(const fs::path& path, std::uint32_t width, std::uint32_t height,
                         const std::vector<std::string>& aovs, const ImagePlacement& placement)
    : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.path = path;
  s.where = path.string();
  s.fmt = check_output_path(path, aovs);
  s.width = width;
  s.height = height;
  auto has = [&](const char* a) { return std::find(aovs.begin(), aovs.end(), a) != aovs.end(); };
  s.albedo = has("albedo");
  s.normal = has("normal");
  s.depth = has("depth");
  s.primid = has("primid");
  s.aov = !aovs.empty();

  std::vector<std::string> names = {"R", "G", "B"};
  if (s.albedo) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
  if (s.normal) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
  if (s.depth) names.push_back("Z");
  if (s.primid) names.push_back("primid");
  s.channels = int(names.size());
  s.spec = OIIO::ImageSpec(int(width), int(height), s.channels,
                           s.fmt == ImageFormat::png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  OIIO::ImageSpec& spec = s.spec;
  if (s.fmt == ImageFormat::png) {
    spec.attribute("oiio:ColorSpace", "sRGB");
  } else {
    spec.channelnames = names;
    spec.attribute("oiio:ColorSpace", "Linear");
    if (placement.full_width) {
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
  }
  s.band_rows = std::uint32_t(std::clamp<std::size_t>(kBandPixels / std::max<std::uint32_t>(width, 1), 1, height));
  const std::size_t band = std::size_t(s.band_rows) * width * std::size_t(s.channels);
  if (s.fmt == ImageFormat::png)
    s.band_u.resize(band);
  else
    s.band_f.resize(band);

  // The format comes from the target's extension; the bytes go to our exclusively created
  // temporary through an IOProxy, so OpenImageIO never opens a path (and follows no link).
  s.out = OIIO::ImageOutput::create(s.where);
  if (!s.out) throw Error(s.where, "OpenImageIO cannot write this format: " + OIIO::geterror());
  s.temp = std::make_unique<TempFile>(path, "tmp");
  if (s.out->supports("ioproxy")) {
    s.file = ::fdopen(s.temp->fd(), "wb");
    if (!s.file) throw Error(s.where, "cannot write the temporary image");
    s.temp->release_fd();  // fclose() closes it now
    s.proxy = std::make_unique<OIIO::Filesystem::IOFile>(s.file, OIIO::Filesystem::IOProxy::Write);
    if (!s.out->set_ioproxy(s.proxy.get())) s.fail_oiio("cannot write through an IOProxy");
  } else {
    // A writer without IOProxy support opens the temporary itself; it is ours already.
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
  if (s.aov && aov.size() != radiance.size()) throw Error(s.where, "AOVs requested but the render kept none");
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
  const std::string err = ok ? std::string() : s.out->geterror();
  s.out.reset();
  s.proxy.reset();
  const bool closed = !s.file || std::fclose(s.file) == 0;
  s.file = nullptr;
  if (!ok || !closed) {
    s.temp->discard();
    std::string msg = err.empty() ? "write failed" : err;
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(s.where, msg);
  }
  s.temp->commit();
  s.finished = true;
}

void write_image(const fs::path& path, const RenderResult& r, const std::vector<std::string>& aovs,
                 std::uint32_t full_width, std::uint32_t full_height) {
  const ImagePlacement at{r.region.x, r.region.y, full_width, full_height};
  ImageWriter w(path, r.width, r.height, aovs, at);
  w.write(r.image, aovs.empty() ? std::span<const gpu::AovItem>() : std::span<const gpu::AovItem>(r.aov));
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
  const bool srgb = spec.format == OIIO::TypeDesc::UINT8;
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
