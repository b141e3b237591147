#include "texture_decode.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "error.h"

namespace raio {

std::string sniff_image_format(std::span<const unsigned char> b) {
  auto starts = [&](const char* magic, std::size_t n, std::size_t at = 0) {
    return b.size() >= at + n && std::memcmp(b.data() + at, magic, n) == 0;
  };
  if (starts("\x89PNG\r\n\x1a\n", 8)) return "png";
  if (starts("\xff\xd8\xff", 3)) return "jpeg";
  if (starts("\xabKTX 20\xbb", 8)) return "ktx2";
  if (starts("RIFF", 4) && starts("WEBP", 4, 8)) return "webp";
  return "";
}

namespace {

std::string oiio_error(const std::string& what) {
  std::string e = OIIO::geterror();
  for (char& c : e)
    if (c == '\n' || c == '\r') c = ' ';
  while (!e.empty() && e.back() == ' ') e.pop_back();
  return e.empty() ? what : what + ": " + e;
}

}  // namespace

bool decode_texture_image(std::span<const unsigned char> bytes, Rgba8Image& out, std::string& why) {
  const std::string format = sniff_image_format(bytes);
  if (format == "ktx2") {
    why = "is KTX2 (KHR_texture_basisu), which is not supported";
    return false;
  }
  if (format != "png" && format != "jpeg") {
    why = format.empty() ? "is not a PNG or JPEG image" : "is " + format + ", which is not supported (PNG, JPEG)";
    return false;
  }
  OIIO::Filesystem::IOMemReader mem(bytes.data(), bytes.size());
  OIIO::ImageSpec config;
  // glTF's alpha is straight; OIIO would premultiply PNG colour by it.
  config.attribute("oiio:UnassociatedAlpha", 1);
  // Created by format and fed from memory: OIIO never looks for a file.
  auto in = OIIO::ImageInput::create(format == "png" ? "png" : "jpeg");
  OIIO::ImageSpec header;
  if (!in || !in->set_ioproxy(&mem) || !in->open("texture." + format, header, config)) {
    why = in ? "cannot be decoded: " + in->geterror() : oiio_error("cannot be decoded");
    for (char& c : why)
      if (c == '\n' || c == '\r') c = ' ';
    return false;
  }
  const OIIO::ImageSpec& spec = in->spec();
  const std::int64_t w = spec.width, h = spec.height;
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide ||
      std::uint64_t(w) * std::uint64_t(h) > kMaxTexturePixels) {
    why = "declares " + std::to_string(w) + "x" + std::to_string(h) + " texels, more than the limit of " +
          std::to_string(kMaxTextureSide) + " per side and " + std::to_string(kMaxTexturePixels) +
          " in all (see README \"Limits\")";
    in->close();
    return false;
  }
  const int channels = spec.nchannels;
  if (channels < 1 || channels > 4) {
    why = "has " + std::to_string(channels) + " channels (1 to 4 are read)";
    return false;
  }
  std::vector<std::uint8_t> px(std::size_t(w) * std::size_t(h) * std::size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::UINT8, px.data())) {
    std::string e = in->geterror();
    for (char& c : e)
      if (c == '\n' || c == '\r') c = ' ';
    why = "cannot be decoded" + (e.empty() ? std::string() : ": " + e);
    return false;
  }
  in->close();
  out.width = std::uint32_t(w);
  out.height = std::uint32_t(h);
  out.rgba.assign(std::size_t(w) * std::size_t(h) * 4, 255);
  for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i) {
    const std::uint8_t* s = &px[i * std::size_t(channels)];
    std::uint8_t* d = &out.rgba[i * 4];
    if (channels <= 2) {
      d[0] = d[1] = d[2] = s[0];
      if (channels == 2) d[3] = s[1];
    } else {
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
      if (channels == 4) d[3] = s[3];
    }
  }
  return true;
}

void check_environment_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path.string(), "environment file not found");
}

std::vector<float> read_environment(const std::filesystem::path& path, std::uint32_t& width, std::uint32_t& height) {
  const std::string where = path.string();
  check_environment_file(path);
  auto in = OIIO::ImageInput::open(where);
  if (!in) throw Error(where, oiio_error("cannot read the environment image"));
  const OIIO::ImageSpec& spec = in->spec();
  const std::int64_t w = spec.width, h = spec.height;
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide || std::uint64_t(w) * std::uint64_t(h) > kMaxTexturePixels)
    throw Error(where, "environment of " + std::to_string(w) + "x" + std::to_string(h) +
                           " texels exceeds the limit of " + std::to_string(kMaxTextureSide) + " per side");
  const int channels = spec.nchannels;
  std::vector<float> px(std::size_t(w) * std::size_t(h) * std::size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data()))
    throw Error(where, "cannot decode the environment image: " + in->geterror());
  in->close();
  // 8-bit files (PNG, JPEG) are sRGB-encoded; OIIO hands their values over as they are.
  const bool srgb = spec.format.basetype == OIIO::TypeDesc::UINT8;
  std::vector<float> rgb(std::size_t(w) * std::size_t(h) * 3);
  for (std::size_t i = 0; i < std::size_t(w) * std::size_t(h); ++i)
    for (int c = 0; c < 3; ++c) {
      float v = px[i * std::size_t(channels) + std::size_t(std::min(c, channels - 1))];
      if (!std::isfinite(v) || v < 0.0f) v = 0.0f;
      rgb[i * 3 + std::size_t(c)] = srgb ? float(srgb_to_linear(v)) : v;
    }
  width = std::uint32_t(w);
  height = std::uint32_t(h);
  return rgb;
}

}  // namespace raio
