// Every output format `raio render -o` writes (issue 13 point 4): each written from a known
// image and read back with OpenImageIO, against expectations computed here independently of
// the writer (sRGB codes in double precision, half rounding by hand, RGBE's documented
// precision), every writable format streamed in bands equal to the image written whole, and
// each impossible combination of options refused by the command line before rendering.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "engine/error.h"
#include "engine/image_io.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;
using namespace raio;

namespace {

// sRGB's encoding (IEC 61966-2-1) in double, written apart from the writer's.
double srgb_encode(double v) {
  if (!(v > 0.0)) return 0.0;
  if (v >= 1.0) return 1.0;
  return v <= 0.0031308 ? 12.92 * v : 1.055 * std::exp(std::log(v) / 2.4) - 0.055;
}
unsigned expected_code(float v, unsigned max) { return unsigned(std::floor(srgb_encode(v) * max + 0.5)); }

// Nearest half (IEEE binary16, ties to even), computed by hand: 11 significant bits above
// 2^-14, a fixed step of 2^-24 below it (subnormals); 65520 and beyond overflow.
float to_half(float x) {
  const double a = std::fabs(double(x));
  if (a == 0.0) return x;
  if (a >= 65520.0) return std::copysign(INFINITY, x);
  int e = 0;
  std::frexp(a, &e);  // a = m 2^e, m in [0.5, 1): the leading bit is 2^(e-1)
  const int lead = std::max(e - 1, -14);
  const double step = std::ldexp(1.0, lead - 10);
  return float(std::copysign(std::nearbyint(a / step) * step, double(x)));  // ties to even
}

// Radiance that visits every regime: black, the linear toe, the breakpoint, mid-tones, 1 and
// above (clamped), spread by a golden-ratio sequence so that neighbouring codes all occur.
RenderResult ramp(std::uint32_t w, std::uint32_t h) {
  RenderResult r;
  r.width = w;
  r.height = h;
  const float special[] = {0.0f, 1e-5f, 0.0031308f, 0.04045f, 0.18f, 0.5f, 0.99999f, 1.0f, 1.5f, 7.0f};
  double t = 0.0;
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i) {
    glm::vec3 c;
    for (int k = 0; k < 3; ++k) {
      t = std::fmod(t + 0.6180339887498949, 1.0);
      c[k] = i < 4 ? special[(i * 3 + std::size_t(k)) % 10] : float(t * t * 1.1);  // t^2: dense near black
    }
    r.image.push_back(c);
  }
  return r;
}

// A smooth image for lossy codecs (JPEG, WebP) and GIF's palette: flat colour blocks of 32 x 32
// (JPEG's colour subsampling blurs their edges: compare inside them, see inside_block).
constexpr std::uint32_t kBlock = 32;
RenderResult blocks(std::uint32_t w, std::uint32_t h) {
  RenderResult r;
  r.width = w;
  r.height = h;
  const glm::vec3 colours[] = {{0.02f, 0.05f, 0.3f}, {0.8f, 0.2f, 0.05f}, {0.18f, 0.18f, 0.18f}, {0.9f, 0.9f, 0.6f}};
  for (std::uint32_t y = 0; y < h; ++y)
    for (std::uint32_t x = 0; x < w; ++x) r.image.push_back(colours[(x / kBlock + y / kBlock) % 4]);
  return r;
}
bool inside_block(std::size_t i, std::uint32_t w) {
  const std::size_t x = i % w % kBlock, y = i / w % kBlock;
  return x >= 4 && x < kBlock - 4 && y >= 4 && y < kBlock - 4;
}

struct Read {
  OIIO::ImageSpec spec;
  std::vector<float> px;  // all channels, float (0..1 for integer files)
};
Read read_back(const fs::path& p, OIIO::TypeDesc as = OIIO::TypeDesc::FLOAT) {
  Read r;
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p << ": " << OIIO::geterror();
  if (!in) return r;
  r.spec = in->spec();
  r.px.resize(r.spec.image_pixels() * std::size_t(r.spec.nchannels));
  if (as == OIIO::TypeDesc::FLOAT) {
    EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::FLOAT, r.px.data())) << p;
  } else {
    // Integer codes exactly as stored: read as the file's own type, widened here.
    std::vector<std::uint16_t> u16(r.px.size());
    std::vector<unsigned char> u8(r.px.size());
    const bool ok = as == OIIO::TypeDesc::UINT16
                        ? in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT16, u16.data())
                        : in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeDesc::UINT8, u8.data());
    EXPECT_TRUE(ok) << p;
    for (std::size_t i = 0; i < r.px.size(); ++i) r.px[i] = as == OIIO::TypeDesc::UINT16 ? u16[i] : u8[i];
  }
  return r;
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

// The 16-bit encoding rounds the exact value: every code the writer gives is the one double
// arithmetic gives, over a dense sweep of [0, 1] and the regions around the breakpoint.
TEST(ImageFormats, SrgbCodesRoundTheExactEncoding) {
  std::size_t checked = 0;
  auto check = [&](float v) {
    ASSERT_EQ(unsigned(linear_to_srgb16(v)), expected_code(v, 65535)) << v;
    ASSERT_EQ(unsigned(linear_to_srgb8(v)), expected_code(v, 255)) << v;
    ++checked;
  };
  for (std::uint32_t i = 0; i <= (1u << 20); ++i) check(float(i) / float(1u << 20));
  for (float v = 0.0031308f, n = 0; n < 2000; ++n) {  // float neighbours of the breakpoint
    check(v);
    v = std::nextafter(v, 1.0f);
  }
  for (float v : {0.0f, -1.0f, NAN, 1.0f, 2.0f, INFINITY, 1e-30f}) check(v);
  EXPECT_EQ(linear_to_srgb16(NAN), 0);
  EXPECT_EQ(linear_to_srgb16(1.0f), 65535);
  EXPECT_GT(checked, 1000000u);
}

// Lossless display-referred formats hold exactly the sRGB codes of the radiance, at 8 bits
// and, where the format has them, 16.
TEST(ImageFormats, DisplayFormatsHoldTheSrgbCodes) {
  const auto dir = test::temp_dir("formats-display");
  const RenderResult r = ramp(97, 61);
  struct Case {
    const char* ext;
    int bits;
  };
  std::vector<Case> cases = {{".png", 8}, {".png", 16}, {".tif", 8}, {".tif", 16}, {".ppm", 8}, {".bmp", 8},
                             {".tga", 8}, {".sgi", 8},  {".sgi", 16}, {".dpx", 8}, {".dpx", 16}, {".rla", 8},
                             {".rla", 16}};
  for (const Case& c : cases) {
    const fs::path p = dir / ("img" + std::to_string(c.bits) + c.ext);
    OutputOptions o;
    o.bit_depth = c.bits == 8 ? 0 : c.bits;  // 8 is each format's default
    const ImageFormat f = check_output_path(p, {}, o);
    EXPECT_FALSE(f.linear) << c.ext;
    write_image(p, r, {}, 0, 0, o);
    const OIIO::TypeDesc type = c.bits == 16 ? OIIO::TypeDesc::UINT16 : OIIO::TypeDesc::UINT8;
    const Read got = read_back(p, type);
    ASSERT_EQ(got.spec.width, 97) << p;
    ASSERT_EQ(got.spec.height, 61) << p;
    ASSERT_EQ(got.spec.nchannels, 3) << p;
    EXPECT_EQ(got.spec.format, type) << p;
    const unsigned max = c.bits == 16 ? 65535 : 255;
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < r.image.size(); ++i)
      for (int k = 0; k < 3; ++k)
        if (got.px[i * 3 + std::size_t(k)] != float(expected_code(r.image[i][k], max))) ++wrong;
    EXPECT_EQ(wrong, 0u) << p;
  }
  // Every code 0..255 occurs, so the comparison covered the whole 8-bit range.
  std::vector<bool> seen(256);
  for (const auto& c : r.image)
    for (int k = 0; k < 3; ++k) seen[expected_code(c[k], 255)] = true;
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), 256);
  fs::remove_all(dir);
}

// Lossy codecs and palettes: 8-bit sRGB, close to the codes on flat colour blocks.
TEST(ImageFormats, LossyAndPaletteFormatsAreNearTheSrgbCodes) {
  const auto dir = test::temp_dir("formats-lossy");
  const RenderResult r = blocks(128, 64);
  for (const char* ext : {".jpg", ".webp", ".gif", ".ico"}) {
    const fs::path p = dir / (std::string("img") + ext);
    EXPECT_FALSE(check_output_path(p, {}).linear) << ext;
    write_image(p, r, {});
    const Read got = read_back(p, OIIO::TypeDesc::UINT8);
    ASSERT_EQ(got.spec.width, 128) << p;
    ASSERT_GE(got.spec.nchannels, 3) << p;  // GIF and ICO add alpha
    EXPECT_EQ(got.spec.format, OIIO::TypeDesc::UINT8) << p;
    const std::size_t nc = std::size_t(got.spec.nchannels);
    double sum = 0.0, worst = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < r.image.size(); ++i)
      for (int k = 0; k < 3 && inside_block(i, r.width); ++k, ++n) {
        const double d = std::fabs(got.px[i * nc + std::size_t(k)] - double(expected_code(r.image[i][k], 255)));
        sum += d;
        worst = std::max(worst, d);
      }
    const double mean = sum / double(n);
    EXPECT_LT(mean, 1.5) << p << " mean error in codes";
    EXPECT_LE(worst, 4.0) << p << " worst error in codes";
  }
  fs::remove_all(dir);
}

// EXR float is the radiance bit for bit; half rounds each colour channel to the nearest half
// (ties to even, subnormals, the largest finite value), while Z and primid stay float.
TEST(ImageFormats, ExrFloatIsExactAndHalfRoundsToNearest) {
  const auto dir = test::temp_dir("formats-exr");
  RenderResult r = ramp(64, 32);
  // Half's corner cases at the front: ties (1 + 2^-11 rounds down to 1, 1 + 3 2^-11 up to even),
  // a subnormal, the smallest normal, the largest finite value, a value just below 2^-24 / 2.
  const float corner[] = {1.0f + 0x1p-11f, 1.0f + 3 * 0x1p-11f, 0x1p-20f, 0x1p-14f, 65504.0f, 0x1.8p-26f,
                          -0.3f,           2049.0f,             0.1f,     1e-7f,    65519.0f,  3.14159f};
  for (std::size_t i = 0; i < 4; ++i) r.image[i] = {corner[i * 3], corner[i * 3 + 1], corner[i * 3 + 2]};
  for (std::size_t i = 0; i < r.image.size(); ++i) {
    gpu::AovItem a{};
    a.depth = 1000.0f + float(i) * 0.001f;  // not representable in half
    a.z = 900.0f + float(i) * 0.003f;
    a.alpha = float(i % 5) * 0.25f;
    a.primid = std::uint32_t(i * 37 + 3000);  // beyond half's exact integers
    a.normal = {r.image[i].y, -r.image[i].x, 0.5f};
    a.albedo = r.image[i] * 0.5f;
    r.aov.push_back(a);
  }
  const std::vector<std::string> aovs = {"depth", "z", "normal", "albedo", "primid"};
  for (const char* type : {"float", "half"}) {
    const bool half = std::string(type) == "half";
    const fs::path p = dir / (std::string(type) + ".exr");
    OutputOptions o;
    if (half) o.exr_type = "half";
    o.alpha = true;
    write_image(p, r, aovs, 0, 0, o);
    const Read got = read_back(p);
    ASSERT_EQ(got.spec.nchannels, 13);
    const auto& names = got.spec.channelnames;
    auto idx = [&](const char* n) { return std::size_t(std::find(names.begin(), names.end(), n) - names.begin()); };
    EXPECT_EQ(got.spec.channelformat(int(idx("R"))), half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.channelformat(int(idx("albedo.G"))), half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.channelformat(int(idx("N.Z"))), half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.channelformat(int(idx("A"))), half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.alpha_channel, int(idx("A")));
    EXPECT_EQ(got.spec.channelformat(int(idx("depth"))), OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.channelformat(int(idx("Z"))), OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.channelformat(int(idx("primid"))), OIIO::TypeDesc::FLOAT);
    EXPECT_EQ(got.spec.get_string_attribute("oiio:ColorSpace"), "Linear");
    auto want = [&](float v) { return half ? to_half(v) : v; };
    std::size_t wrong = 0;
    for (std::size_t i = 0; i < r.image.size(); ++i) {
      const float* px = &got.px[i * 13];
      for (int k = 0; k < 3; ++k) {
        wrong += px[idx("R") + std::size_t(k)] != want(r.image[i][k]);
        wrong += px[idx("albedo.R") + std::size_t(k)] != want(r.aov[i].albedo[k]);
      }
      wrong += px[idx("N.X")] != want(r.aov[i].normal.x);
      wrong += px[idx("A")] != r.aov[i].alpha;  // quarters: exact in half
      wrong += px[idx("depth")] != r.aov[i].depth;
      wrong += px[idx("Z")] != r.aov[i].z;
      wrong += px[idx("primid")] != float(r.aov[i].primid);
    }
    EXPECT_EQ(wrong, 0u) << p;
  }
  // The corner cases came out as binary16 defines them (a check of to_half itself).
  EXPECT_EQ(to_half(1.0f + 0x1p-11f), 1.0f);
  EXPECT_EQ(to_half(1.0f + 3 * 0x1p-11f), 1.0f + 0x1p-9f);
  EXPECT_EQ(to_half(0x1.8p-26f), 0.0f);  // below half the smallest subnormal
  EXPECT_EQ(to_half(65519.0f), 65504.0f);
  EXPECT_EQ(to_half(2049.0f), 2048.0f);
  fs::remove_all(dir);
}

// HDR is linear RGBE: a shared exponent and an 8-bit mantissa per channel, so each channel is
// within one mantissa step of the pixel's largest channel (max / 128) of the radiance.
TEST(ImageFormats, HdrHoldsRadianceWithinRgbePrecision) {
  const auto dir = test::temp_dir("formats-hdr");
  RenderResult r = ramp(64, 32);
  for (std::size_t i = 0; i < r.image.size(); i += 5) r.image[i] *= 1000.0f;  // beyond any display range
  const fs::path p = dir / "img.hdr";
  EXPECT_TRUE(check_output_path(p, {}).linear);
  write_image(p, r, {});
  const Read got = read_back(p);
  ASSERT_EQ(got.spec.nchannels, 3);
  EXPECT_EQ(got.spec.format, OIIO::TypeDesc::FLOAT);
  std::size_t wrong = 0, exact = 0;
  for (std::size_t i = 0; i < r.image.size(); ++i) {
    const glm::vec3 c = r.image[i];
    const float m = std::max({c.x, c.y, c.z});
    for (int k = 0; k < 3; ++k) {
      const float g = got.px[i * 3 + std::size_t(k)];
      wrong += std::fabs(g - c[k]) > m / 128.0f;
      exact += g == c[k];
    }
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_LT(exact, r.image.size() * 3) << "RGBE is lossy: some value must have moved";
  fs::remove_all(dir);
}

// --bit-depth 32 on TIFF is linear float, the radiance bit for bit (no sRGB, no clamping).
TEST(ImageFormats, Tiff32IsLinearFloat) {
  const auto dir = test::temp_dir("formats-tif32");
  RenderResult r = ramp(50, 20);
  const fs::path p = dir / "img.tif";
  OutputOptions o;
  o.bit_depth = 32;
  EXPECT_TRUE(check_output_path(p, {}, o).linear);
  write_image(p, r, {}, 0, 0, o);
  const Read got = read_back(p);
  ASSERT_EQ(got.spec.nchannels, 3);
  EXPECT_EQ(got.spec.format, OIIO::TypeDesc::FLOAT);
  ASSERT_EQ(got.px.size(), r.image.size() * 3);
  EXPECT_EQ(std::memcmp(got.px.data(), r.image.data(), got.px.size() * sizeof(float)), 0);
  fs::remove_all(dir);
}

// Every format OpenImageIO can write is either accepted and streamed in bands, giving the same
// pixels as the image written whole, or refused with a reason; none is silently broken.
TEST(ImageFormats, EveryWritableFormatStreamsInBandsOrIsRefused) {
  const auto dir = test::temp_dir("formats-bands");
  const RenderResult r = blocks(600, 130);  // 65536-pixel bands: 109 rows, so two bands
  std::vector<std::string> accepted, refused;
  for (const auto& [name, exts] : OIIO::get_extension_map()) {
    auto probe = OIIO::ImageOutput::create(name);
    if (!probe || exts.empty()) continue;
    const std::string ext = "." + exts.front();
    const fs::path whole = dir / ("whole" + ext), chunked = dir / ("chunked" + ext);
    try {
      check_output_path(whole, {});
    } catch (const UsageError& e) {
      refused.push_back(name);
      EXPECT_NE(std::string(e.what()).find("cannot hold the image"), std::string::npos) << e.what();
      continue;
    }
    accepted.push_back(name);
    // ICO holds at most 256 x 256: one band there.
    const RenderResult img = name == "ico" ? blocks(200, 100) : r;
    write_image(whole, img, {});
    ImageWriter w(chunked, img.width, img.height, {});
    std::size_t at = 0;
    for (std::size_t n : {std::size_t(1), std::size_t(599), std::size_t(40000), std::size_t(33000)}) {
      n = std::min(n, img.image.size() - at);
      w.write({img.image.data() + at, n}, {});
      at += n;
    }
    w.write({img.image.data() + at, img.image.size() - at}, {});
    w.finish();
    const Read a = read_back(whole), b = read_back(chunked);
    EXPECT_EQ(a.spec.width, int(img.width)) << name;
    EXPECT_EQ(a.spec.height, int(img.height)) << name;
    ASSERT_EQ(a.px.size(), b.px.size()) << name;
    EXPECT_TRUE(a.px == b.px) << name << ": bands differ from the whole image";
  }
  std::sort(refused.begin(), refused.end());
  EXPECT_EQ(refused, (std::vector<std::string>{"heif", "iff", "null", "term", "zfile"}));
  for (const char* must : {"png", "jpeg", "tiff", "pnm", "bmp", "targa", "openexr", "hdr", "webp"})
    EXPECT_NE(std::find(accepted.begin(), accepted.end(), must), accepted.end()) << must;
  // Nothing but the finished files: no temporary stayed behind.
  for (const std::string& f : listing(dir)) EXPECT_NE(f.front(), '.') << f;
  fs::remove_all(dir);
}

// A crop is placed in the frame only by EXR; the other formats hold its pixels alone. The
// metadata goes wherever OpenImageIO maps it (Software in PNG, TIFF and JPEG).
TEST(ImageFormats, CropsAndMetadata) {
  const auto dir = test::temp_dir("formats-crop");
  RenderResult r = ramp(30, 20);
  r.region = {10, 5, 30, 20};
  for (const char* ext : {".exr", ".png", ".tif", ".jpg"}) {
    const fs::path p = dir / (std::string("crop") + ext);
    ImageWriter w(p, r.width, r.height, {}, ImagePlacement{10, 5, 100, 50});
    w.set_attribute("Software", std::string("raio test"));
    w.write(r.image, {});
    w.finish();
    const Read got = read_back(p);
    EXPECT_EQ(got.spec.width, 30) << ext;
    EXPECT_EQ(got.spec.height, 20) << ext;
    const bool exr = std::string(ext) == ".exr";
    EXPECT_EQ(got.spec.x, exr ? 10 : 0) << ext;
    EXPECT_EQ(got.spec.y, exr ? 5 : 0) << ext;
    EXPECT_EQ(got.spec.full_width, exr ? 100 : 30) << ext;
    EXPECT_EQ(got.spec.get_string_attribute("Software"), "raio test") << ext;
  }
  fs::remove_all(dir);
}

// PPM at 16 bits: OpenImageIO 2.4's PNM writer truncates 16-bit samples, so the request is
// refused while that holds, and written (and exact) once a fixed OpenImageIO is installed.
TEST(ImageFormats, Ppm16FollowsWhatTheWriterCanDo) {
  const auto dir = test::temp_dir("formats-ppm16");
  OutputOptions o;
  o.bit_depth = 16;
  const fs::path p = dir / "img.ppm";
  bool accepted = true;
  try {
    check_output_path(p, {}, o);
  } catch (const UsageError& e) {
    accepted = false;
    EXPECT_NE(std::string(e.what()).find("--bit-depth"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncates"), std::string::npos) << e.what();
  }
  if (accepted) {
    const RenderResult r = ramp(40, 30);
    write_image(p, r, {}, 0, 0, o);
    const Read got = read_back(p, OIIO::TypeDesc::UINT16);
    for (std::size_t i = 0; i < r.image.size(); ++i)
      for (int k = 0; k < 3; ++k) ASSERT_EQ(got.px[i * 3 + std::size_t(k)], float(expected_code(r.image[i][k], 65535)));
  }
  EXPECT_TRUE(listing(dir).empty());
  fs::remove_all(dir);
}

// Through the command line: each impossible combination is one usage line (exit 2) naming the
// option and the file, given before the scene is even loaded (the scene does not exist), and
// leaving no file and no temporary.
TEST(ImageFormatsCli, ImpossibleCombinationsAreRefusedBeforeRendering) {
  const auto dir = test::temp_dir("formats-cli-errors");
  struct Case {
    std::string options, file, names;
  };
  const std::vector<Case> cases = {
      {"--bit-depth 16", "x.jpg", "--bit-depth"},   {"--bit-depth 16", "x.bmp", "--bit-depth"},
      {"--bit-depth 16", "x.tga", "--bit-depth"},   {"--bit-depth 16", "x.webp", "--bit-depth"},
      {"--bit-depth 8", "x.exr", "--bit-depth"},    {"--bit-depth 16", "x.hdr", "--bit-depth"},
      {"--bit-depth 32", "x.png", "--bit-depth"},   {"--exr-type half", "x.png", "--exr-type"},
      {"--exr-type float", "x.tif", "--exr-type"},  {"--exr-type half", "x.hdr", "--exr-type"},
      {"--aov depth", "x.tif", "--aov"},            {"--aov normal,albedo", "x.hdr", "--aov"},
      {"--aov z", "x.png", "--aov"},                {"--alpha", "x.jpg", "--alpha"},
      {"--alpha", "x.tif", "--alpha"},              {"--alpha", "x.hdr", "--alpha"},
      {"", "x.xyz", "format"},                      {"", "x.iff", "cannot hold"},
      {"", "x.pgm", ".ppm"},                        {"", "noextension", "extension"}};
  for (const Case& c : cases) {
    const fs::path out = dir / c.file;
    const std::string args = "render " + (dir / "missing.gltf").string() + " " + c.options + " -o " + out.string();
    const auto r = test::run_raio(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_EQ(test::line_count(r.out), 1) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.names), std::string::npos) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(out.string()), std::string::npos) << "names the file: " << args << "\n" << r.out;
    EXPECT_EQ(r.out.find("missing.gltf"), std::string::npos) << "checked before loading: " << r.out;
  }
  // Values neither option takes, whatever the file.
  for (const std::string& bad : {std::string("--bit-depth 12 -o x.png"), std::string("--exr-type double -o x.exr"),
                                 std::string("--bit-depth 64 -o x.png")}) {
    const auto r = test::run_raio("render " + (dir / "missing.gltf").string() + " " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << "\n" << r.out;
    EXPECT_EQ(test::line_count(r.out), 1) << bad << "\n" << r.out;
    EXPECT_NE(r.out.find(bad.substr(0, bad.find(' '))), std::string::npos) << r.out;
  }
  EXPECT_TRUE(listing(dir).empty()) << "no output and no temporary";
  fs::remove_all(dir);
}

// A real render in each kind of format: display-referred files get --exposure/--tonemap and
// sRGB (8-bit PNG and TIFF equal; 16-bit TIFF the same codes at 16 bits), linear ones the
// radiance untouched by the display flags (float TIFF equal to EXR; half EXR its rounding;
// HDR within RGBE's precision).
TEST(ImageFormatsCli, DisplayFormatsGetTheDisplayTransformLinearOnesDoNot) {
  const auto dir = test::temp_dir("formats-cli-render");
  const std::string base = "render paper:f9 --width 48 --height 32 --spp 2 --backend cpu -q ";
  const std::string display = "--exposure 1 --tonemap agx ";
  auto render = [&](const std::string& opts, const char* file) {
    const auto r = test::run_raio(base + opts + " -o " + (dir / file).string());
    EXPECT_EQ(r.exit_code, 0) << opts << " " << file << "\n" << r.out;
  };
  render(display, "a.png");
  render("", "plain.png");
  render(display, "a.tif");
  render(display + "--bit-depth 16", "a16.tif");
  render(display + "--bit-depth 16", "a16.png");
  render(display + "--bit-depth 32", "a32.tif");
  render(display, "a.jpg");
  render(display, "a.exr");
  render("", "plain.exr");
  render(display + "--exr-type half", "half.exr");
  render(display, "a.hdr");
  const Read png = read_back(dir / "a.png", OIIO::TypeDesc::UINT8), plain = read_back(dir / "plain.png", OIIO::TypeDesc::UINT8);
  const Read tif = read_back(dir / "a.tif", OIIO::TypeDesc::UINT8);
  const Read tif16 = read_back(dir / "a16.tif", OIIO::TypeDesc::UINT16), png16 = read_back(dir / "a16.png", OIIO::TypeDesc::UINT16);
  EXPECT_NE(png.px, plain.px) << "the display transform acted on the PNG";
  EXPECT_EQ(png.px, tif.px) << "TIFF gets the same display transform and encoding as PNG";
  EXPECT_EQ(tif16.spec.format, OIIO::TypeDesc::UINT16);
  EXPECT_EQ(tif16.px, png16.px);
  ASSERT_EQ(tif16.px.size(), png.px.size());
  for (std::size_t i = 0; i < png.px.size(); ++i)  // the same encoding at 16 bits: within a code at 8
    ASSERT_LE(std::fabs(std::round(tif16.px[i] * 255.0f / 65535.0f) - png.px[i]), 1.0f) << i;
  const Read jpg = read_back(dir / "a.jpg", OIIO::TypeDesc::UINT8);
  double err = 0.0;
  for (std::size_t i = 0; i < png.px.size(); ++i) err += std::fabs(jpg.px[i] - png.px[i]);
  EXPECT_LT(err / double(png.px.size()), 8.0) << "JPEG: the PNG's codes, lossily";
  // Linear: the display flags change nothing.
  const Read exr = read_back(dir / "a.exr"), exr_plain = read_back(dir / "plain.exr");
  const Read tif32 = read_back(dir / "a32.tif"), half = read_back(dir / "half.exr"), hdr = read_back(dir / "a.hdr");
  EXPECT_EQ(exr.px, exr_plain.px);
  EXPECT_EQ(tif32.spec.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(tif32.px, exr.px) << "float TIFF holds the EXR's radiance";
  ASSERT_EQ(half.px.size(), exr.px.size());
  ASSERT_EQ(hdr.px.size(), exr.px.size());
  for (std::size_t i = 0; i < exr.px.size(); ++i) {
    ASSERT_EQ(half.px[i], to_half(exr.px[i])) << i;
    const std::size_t p = i / 3 * 3;
    const float m = std::max({exr.px[p], exr.px[p + 1], exr.px[p + 2]});
    ASSERT_LE(std::fabs(hdr.px[i] - exr.px[i]), m / 128.0f) << i;
  }
  // The metadata reaches the formats OpenImageIO maps it to.
  for (const char* f : {"a.png", "a.tif", "a.jpg", "a.exr"})
    EXPECT_EQ(read_back(dir / f).spec.get_string_attribute("Software").substr(0, 5), "raio ") << f;
  EXPECT_EQ(exr.spec.get_int_attribute("raio:spp"), 2);
  fs::remove_all(dir);
}

// --alpha: EXR's A is the coverage with the colour as rendered (premultiplied: the default
// background is black); PNG's alpha is the same coverage in 8 bits and its colour the
// unassociated one, the radiance divided by the coverage before sRGB encoding.
TEST(ImageFormatsCli, AlphaIsTheCoverageInPngAndExr) {
  const auto dir = test::temp_dir("formats-cli-alpha");
  const std::string base = "render paper:f9 --width 48 --height 32 --spp 4 --backend cpu -q --alpha ";
  const auto png = test::run_raio(base + "-o " + (dir / "a.png").string());
  const auto exr = test::run_raio(base + "--aov primid -o " + (dir / "a.exr").string());
  ASSERT_EQ(png.exit_code, 0) << png.out;
  ASSERT_EQ(exr.exit_code, 0) << exr.out;
  const Read e = read_back(dir / "a.exr");
  // The PNG's codes as stored: OpenImageIO premultiplies PNG colour on reading unless asked not to.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open((dir / "a.png").string(), &config);
  ASSERT_TRUE(in);
  ASSERT_EQ(in->spec().nchannels, 4);
  EXPECT_EQ(in->spec().alpha_channel, 3);
  std::vector<unsigned char> codes(std::size_t(48 * 32 * 4));
  ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT8, codes.data()));
  in.reset();
  const auto& names = e.spec.channelnames;
  auto idx = [&](const char* n) { return std::size_t(std::find(names.begin(), names.end(), n) - names.begin()); };
  ASSERT_LT(idx("A"), names.size());
  const std::size_t ne = std::size_t(e.spec.nchannels);
  std::size_t partial = 0, wrong_alpha = 0, wrong_colour = 0, wrong_coverage = 0;
  for (std::size_t i = 0; i < std::size_t(48 * 32); ++i) {
    const float a = e.px[i * ne + idx("A")];
    // Four samples: the coverage is a whole number of quarters; a pixel whose sample 0 hit
    // has at least one.
    wrong_coverage += a * 4.0f != std::floor(a * 4.0f) || (e.px[i * ne + idx("primid")] >= 0.0f && a == 0.0f);
    partial += a > 0.0f && a < 1.0f;
    wrong_alpha += codes[i * 4 + 3] != std::lround(a * 255.0f);
    if (a > 0.0f)
      for (int k = 0; k < 3; ++k)
        wrong_colour += codes[i * 4 + std::size_t(k)] != linear_to_srgb8(e.px[i * ne + idx("R") + std::size_t(k)] / a);
  }
  EXPECT_EQ(wrong_coverage, 0u);
  EXPECT_GT(partial, 0u) << "edges cross some pixels";
  EXPECT_EQ(wrong_alpha, 0u);
  EXPECT_EQ(wrong_colour, 0u);
  fs::remove_all(dir);
}

TEST(ImageFormatsCli, HelpDocumentsTheFormats) {
  const auto r = test::run_raio("render --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* want : {"--bit-depth", "--exr-type", ".jpg", ".tif", ".hdr", ".exr", "sRGB", "linear", "half",
                           "--alpha", "camera-space depth"})
    EXPECT_NE(r.out.find(want), std::string::npos) << want;
}
