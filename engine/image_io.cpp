#include "image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include <OpenImageIO/imageio.h>

#include "error.h"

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

void check_writable_file(const fs::path& path) {
  const std::string where = path.string();
  fs::path dir = path.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(where, "output folder '" + dir.string() + "' does not exist");
  if (::access(dir.c_str(), W_OK) != 0) throw Error(where, "output folder '" + dir.string() + "' is not writable");
  if (fs::is_directory(path, ec)) throw Error(where, "is a folder");
  // Permission bits do not tell everything (root, read-only mounts, /proc): create and remove
  // a probe file where the temporary image will go, so the render never starts in vain.
  const fs::path probe = dir / ("." + path.filename().string() + ".probe");
  {
    std::ofstream f(probe);
    if (!f) throw Error(where, "cannot create files in folder '" + dir.string() + "'");
  }
  fs::remove(probe, ec);
}

ImageFormat check_output_path(const fs::path& path, const std::vector<std::string>& aovs) {
  const std::string where = path.string();
  const std::string ext = lower_ext(path);
  ImageFormat fmt;
  if (ext == ".png")
    fmt = ImageFormat::png;
  else if (ext == ".exr")
    fmt = ImageFormat::exr;
  else
    throw Error(where, "unsupported output format '" + ext + "' (use .png or .exr)");
  for (const auto& a : aovs) {
    if (std::find(kAovNames.begin(), kAovNames.end(), a) == kAovNames.end())
      throw Error("--aov", "unknown AOV '" + a + "' (depth, normal, albedo, primid)");
    if (fmt != ImageFormat::exr) throw Error(where, "AOV channels need an .exr output");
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

void write_image(const fs::path& path, const RenderResult& r, const std::vector<std::string>& aovs) {
  const ImageFormat fmt = check_output_path(path, aovs);
  const std::string where = path.string();
  const int w = int(r.width), h = int(r.height);
  const std::size_t n = std::size_t(w) * std::size_t(h);

  // Temporary name keeps the extension: OIIO picks the format from it.
  std::random_device rd;
  const fs::path tmp = path.parent_path() /
                       ("." + path.stem().string() + ".tmp" + std::to_string(rd() % 1000000) + path.extension().string());
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) throw Error(where, "OpenImageIO cannot write this format: " + OIIO::geterror());

  bool ok = false;
  if (fmt == ImageFormat::png) {
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "sRGB");
    std::vector<unsigned char> px(n * 3);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) px[i * 3 + std::size_t(c)] = linear_to_srgb8(r.image[i][c]);
    ok = out->open(tmp.string(), spec) && out->write_image(OIIO::TypeDesc::UINT8, px.data());
  } else {
    std::vector<std::string> names = {"R", "G", "B"};
    auto has = [&](const char* a) { return std::find(aovs.begin(), aovs.end(), a) != aovs.end(); };
    if (!aovs.empty() && r.aov.size() != n) throw Error(where, "AOVs requested but the render kept none");
    if (has("albedo")) names.insert(names.end(), {"albedo.R", "albedo.G", "albedo.B"});
    if (has("normal")) names.insert(names.end(), {"N.X", "N.Y", "N.Z"});
    if (has("depth")) names.push_back("Z");
    // Float, exact for ids below 2^24; -1 marks a miss.
    if (has("primid")) names.push_back("primid");
    const int nc = int(names.size());
    OIIO::ImageSpec spec(w, h, nc, OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    spec.attribute("oiio:ColorSpace", "Linear");
    std::vector<float> px(n * std::size_t(nc));
    for (std::size_t i = 0; i < n; ++i) {
      float* p = &px[i * std::size_t(nc)];
      int c = 0;
      p[c++] = r.image[i].x;
      p[c++] = r.image[i].y;
      p[c++] = r.image[i].z;
      if (has("albedo")) {
        p[c++] = r.aov[i].albedo.x;
        p[c++] = r.aov[i].albedo.y;
        p[c++] = r.aov[i].albedo.z;
      }
      if (has("normal")) {
        p[c++] = r.aov[i].normal.x;
        p[c++] = r.aov[i].normal.y;
        p[c++] = r.aov[i].normal.z;
      }
      if (has("depth")) p[c++] = r.aov[i].depth;
      if (has("primid")) p[c++] = r.aov[i].primid == gpu::RAIO_NO_HIT ? -1.0f : float(r.aov[i].primid);
    }
    ok = out->open(tmp.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data());
  }
  const std::string err = ok ? std::string() : out->geterror();
  ok = out->close() && ok;
  out.reset();
  std::error_code ec;
  if (!ok) {
    fs::remove(tmp, ec);
    std::string msg = err.empty() ? "write failed" : err;
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw Error(where, msg);
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(where, "cannot rename the finished image into place: " + ec.message());
  }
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
