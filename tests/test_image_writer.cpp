// Output files (issue 14): images streamed band by band must be the image written whole, the
// renderer's tile sink must deliver every pixel once and in order without keeping the frame,
// and temporary files must be exclusive, never follow links and never outlive a failure.
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include "cpu/cpu_backend.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/temp_file.h"
#include "scenes/builtin_scenes.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;
using namespace raio;

namespace {

// Entries of a folder, sorted (temporaries start with '.').
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

RenderResult random_image(std::uint32_t w, std::uint32_t h, std::uint32_t seed) {
  RenderResult r;
  r.width = w;
  r.height = h;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<float> u(-0.5f, 2.0f);
  for (std::size_t i = 0; i < std::size_t(w) * h; ++i) {
    r.image.push_back({u(gen), u(gen), u(gen)});
    gpu::AovItem a{};
    a.depth = u(gen);
    a.z = u(gen);
    a.primid = i % 7 == 0 ? gpu::RAIO_NO_HIT : std::uint32_t(i);
    a.normal = {u(gen), u(gen), u(gen)};
    a.albedo = {u(gen), u(gen), u(gen)};
    r.aov.push_back(a);
  }
  return r;
}

std::vector<float> read_all(const fs::path& p, int& channels) {
  auto in = OIIO::ImageInput::open(p.string());
  EXPECT_TRUE(in) << p;
  if (!in) return {};
  const OIIO::ImageSpec& spec = in->spec();
  channels = spec.nchannels;
  std::vector<float> px(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(channels));
  EXPECT_TRUE(in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, px.data()));
  return px;
}

const std::vector<std::string> kAllAovs = {"depth", "z", "normal", "albedo", "primid"};

}  // namespace

// A width whose bands hold partial tiles: 1000 px wide, 65536-pixel bands = 65 rows.
TEST(ImageWriter, BandsInAnyChunksEqualTheWholeImage) {
  const auto dir = test::temp_dir("writer-bands");
  const RenderResult r = random_image(1000, 301, 1);
  // Each kind of band buffer: float (EXR, also as half), 8-bit and 16-bit codes.
  struct Case {
    const char* name;
    const char* ext;
    OutputOptions options;
  };
  const Case cases[] = {{"", ".exr", {}}, {"", ".png", {}}, {"-half", ".exr", {0, "half"}}, {"-16", ".tif", {16, ""}}};
  for (const Case& c : cases) {
    const std::string ext = std::string(c.name) + c.ext;
    const std::vector<std::string> aovs = std::string(c.ext) == ".exr" ? kAllAovs : std::vector<std::string>{};
    const fs::path whole = dir / ("whole" + ext), chunked = dir / ("chunked" + ext);
    // The reference: every pixel in one call.
    write_image(whole, r, aovs, 0, 0, c.options);
    ImageWriter w(chunked, r.width, r.height, aovs, {}, c.options);
    EXPECT_EQ(w.band_rows(), 65u);
    std::size_t at = 0;
    for (std::size_t n : {std::size_t(1), std::size_t(999), std::size_t(65000), std::size_t(1), std::size_t(70000)}) {
      w.write({r.image.data() + at, n}, aovs.empty() ? std::span<const gpu::AovItem>()
                                                     : std::span<const gpu::AovItem>(r.aov.data() + at, n));
      at += n;
    }
    const std::size_t rest = r.image.size() - at;
    w.write({r.image.data() + at, rest},
            aovs.empty() ? std::span<const gpu::AovItem>() : std::span<const gpu::AovItem>(r.aov.data() + at, rest));
    w.finish();
    int ca = 0, cb = 0;
    const std::vector<float> a = read_all(whole, ca), b = read_all(chunked, cb);
    EXPECT_EQ(ca, std::string(c.ext) == ".exr" ? 12 : 3);
    EXPECT_EQ(ca, cb);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << ext;
  }
  // Spot-check values against the input, independent of the writer (EXR is lossless float).
  int c = 0;
  const std::vector<float> px = read_all(dir / "whole.exr", c);
  ASSERT_EQ(c, 12);
  auto in = OIIO::ImageInput::open((dir / "whole.exr").string());
  const auto names = in->spec().channelnames;
  const auto idx = [&](const char* n) { return std::size_t(std::find(names.begin(), names.end(), n) - names.begin()); };
  for (std::size_t i : {std::size_t(0), std::size_t(7), std::size_t(123456), r.image.size() - 1}) {
    EXPECT_EQ(px[i * 12 + idx("R")], r.image[i].x);
    EXPECT_EQ(px[i * 12 + idx("B")], r.image[i].z);
    EXPECT_EQ(px[i * 12 + idx("depth")], r.aov[i].depth);
    EXPECT_EQ(px[i * 12 + idx("Z")], r.aov[i].z);
    EXPECT_EQ(px[i * 12 + idx("N.Y")], r.aov[i].normal.y);
    EXPECT_EQ(px[i * 12 + idx("albedo.G")], r.aov[i].albedo.y);
    EXPECT_EQ(px[i * 12 + idx("primid")], r.aov[i].primid == gpu::RAIO_NO_HIT ? -1.0f : float(i));
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"chunked-16.tif", "chunked-half.exr", "chunked.exr", "chunked.png",
                                                    "whole-16.tif", "whole-half.exr", "whole.exr", "whole.png"}));
  fs::remove_all(dir);
}

TEST(ImageWriter, UnfinishedOrIncompleteImagesLeaveNothing) {
  const auto dir = test::temp_dir("writer-unfinished");
  const RenderResult r = random_image(64, 64, 2);
  {
    ImageWriter w(dir / "a.exr", 64, 64, {});
    w.write({r.image.data(), 100}, {});
    EXPECT_EQ(listing(dir).size(), 1u) << "the temporary exists while writing";
  }  // destroyed unfinished, as when the render throws
  EXPECT_TRUE(listing(dir).empty());
  {
    ImageWriter w(dir / "b.png", 64, 64, {});
    w.write({r.image.data(), 4095}, {});
    EXPECT_THROW(w.finish(), Error);
  }
  EXPECT_TRUE(listing(dir).empty());
  {
    ImageWriter w(dir / "c.exr", 64, 64, {"depth"});
    EXPECT_THROW(w.write({r.image.data(), 10}, {}), Error) << "AOVs asked for but none given";
  }
  EXPECT_TRUE(listing(dir).empty());
  fs::remove_all(dir);
}

// The renderer with a sink: every pixel once, in order, no frame-sized buffers kept, and the
// same pixels as without a sink (ragged tiles that end mid-row).
TEST(ImageWriter, TileSinkDeliversTheFrameWithoutKeepingIt) {
  Scene scene = load_builtin_scene("paper:f9");
  RenderSettings rs;
  rs.width = 83;
  rs.height = 41;
  rs.spp = 2;
  rs.aov = true;
  rs.max_tile_pixels = 500;
  auto cpu = cpu::make_cpu_backend(2);
  RenderJob job = make_render_job(scene, rs);
  cpu->load_scene(job.prepared);
  const RenderResult whole = render_frame(job, *cpu);
  std::vector<glm::vec3> got;
  std::vector<gpu::AovItem> got_aov;
  std::size_t calls = 0;
  const RenderResult streamed =
      render_frame(job, *cpu, {}, [&](std::size_t first, std::span<const glm::vec3> px, std::span<const gpu::AovItem> aov) {
        EXPECT_EQ(first, got.size());
        EXPECT_LE(px.size(), 500u);
        EXPECT_EQ(aov.size(), px.size());
        got.insert(got.end(), px.begin(), px.end());
        got_aov.insert(got_aov.end(), aov.begin(), aov.end());
        ++calls;
      });
  EXPECT_TRUE(streamed.image.empty());
  EXPECT_TRUE(streamed.aov.empty());
  EXPECT_EQ(calls, (83u * 41u + 499u) / 500u);
  ASSERT_EQ(got.size(), whole.image.size());
  EXPECT_EQ(std::memcmp(got.data(), whole.image.data(), got.size() * sizeof(glm::vec3)), 0);
  ASSERT_EQ(got_aov.size(), whole.aov.size());
  EXPECT_EQ(std::memcmp(got_aov.data(), whole.aov.data(), got_aov.size() * sizeof(gpu::AovItem)), 0);
}

TEST(TempFile, ExclusiveUniqueAndRemovedUnlessCommitted) {
  const auto dir = test::temp_dir("tempfile");
  {
    TempFile a(dir / "x.json", "tmp"), b(dir / "x.json", "tmp");
    EXPECT_NE(a.path(), b.path());
    EXPECT_EQ(a.path().parent_path(), dir);
    EXPECT_EQ(a.path().filename().string().rfind(".x.json.", 0), 0u) << a.path();
    EXPECT_EQ(a.path().extension(), ".json");
    a.write_all("hello", 5);
    a.commit();
  }
  EXPECT_EQ(listing(dir), std::vector<std::string>{"x.json"});
  std::ifstream f(dir / "x.json");
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "hello");
  // The mode is 0666 less the umask, as for any file the user makes.
  const mode_t mask = ::umask(0);
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "x.json").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
  fs::remove_all(dir);
}

TEST(TempFile, FailedRenameIsReportedAndLeavesNoTemporary) {
  const auto dir = test::temp_dir("tempfile-rename");
  fs::create_directories(dir / "target" / "inside");  // a non-empty folder: rename() fails
  TempFile t(dir / "target", "tmp");
  t.write_all("x", 1);
  try {
    t.commit();
    ADD_FAILURE() << "renamed onto a non-empty folder";
  } catch (const Error& e) {
    EXPECT_EQ(e.where(), (dir / "target").string());
    EXPECT_NE(std::string(e.what()).find("rename"), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(dir), std::vector<std::string>{"target"});
  fs::remove_all(dir);
}

TEST(TempFile, ProbeRefusesAFileAsFolder) {
  const auto dir = test::temp_dir("tempfile-probe");
  std::ofstream(dir / "afile") << "x";
  try {
    probe_folder(dir / "afile" / "x.png");
    ADD_FAILURE() << "a file passed as a folder";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a folder"), std::string::npos) << e.what();
  }
  EXPECT_EQ(listing(dir), std::vector<std::string>{"afile"});
  fs::remove_all(dir);
}
