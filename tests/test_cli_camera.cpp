// The camera from the command line (issue 13 point 5): --look-at and --fov against what a
// pinhole sees of a rectangle (hit distance at the centre, the rows and columns it covers,
// computed from the pixel centres), the up vector turning the image, and --width alone giving
// the height of the camera's aspect ratio.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>

#include "support/gltf_writer.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;
using json = nlohmann::json;
using raio::test::run_raio;

namespace {

constexpr float kHalfW = 1.0f, kHalfH = 0.5f;  // the rectangle: 2 x 1 in the plane z = 0

// The rectangle facing +Z, and (optionally) a camera of aspect ratio 2 or an orthographic one.
fs::path write_scene(const fs::path& dir, const std::string& camera) {
  raio::test::GltfWriter w;
  const int pos = w.add_vec3({{-kHalfW, -kHalfH, 0}, {kHalfW, -kHalfH, 0}, {kHalfW, kHalfH, 0},
                              {-kHalfW, -kHalfH, 0}, {kHalfW, kHalfH, 0}, {-kHalfW, kHalfH, 0}});
  w.add_node({{"mesh", w.add_mesh(json::array({raio::test::GltfWriter::primitive(pos)}))}});
  if (camera == "wide")
    w.add_camera({{"type", "perspective"}, {"perspective", {{"yfov", 0.5}, {"aspectRatio", 2.0}, {"znear", 0.1}}}});
  if (camera == "ortho")
    w.add_camera({{"type", "orthographic"}, {"orthographic", {{"xmag", 3.0}, {"ymag", 1.0}, {"znear", 0.1}, {"zfar", 100.0}}}});
  if (!camera.empty()) w.add_node({{"camera", 0}, {"translation", json::array({0.0, 0.0, 10.0})}});
  const fs::path p = dir / (camera.empty() ? "rect.gltf" : "rect-" + camera + ".gltf");
  raio::test::write_text(p, w.gltf_text());
  return p;
}

struct Channels {
  int width = 0, height = 0;
  std::vector<float> z, primid;
  float z_at(int x, int y) const { return z[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
  bool hit(int x, int y) const { return primid[std::size_t(y) * std::size_t(width) + std::size_t(x)] >= 0.0f; }
};

Channels read_aovs(const fs::path& path) {
  Channels c;
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << path;
  if (!in) return c;
  const OIIO::ImageSpec& spec = in->spec();
  c.width = spec.width;
  c.height = spec.height;
  std::vector<float> all(std::size_t(spec.width) * std::size_t(spec.height) * std::size_t(spec.nchannels));
  in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, all.data());
  const int zi = spec.channelindex("Z"), pi = spec.channelindex("primid");
  for (std::size_t i = 0; i < all.size() / std::size_t(spec.nchannels); ++i) {
    if (zi >= 0) c.z.push_back(all[i * std::size_t(spec.nchannels) + std::size_t(zi)]);
    if (pi >= 0) c.primid.push_back(all[i * std::size_t(spec.nchannels) + std::size_t(pi)]);
  }
  return c;
}

// Pixel centres of an n-pixel axis whose half extent on the image plane at distance 1 is
// `half`, falling on an object of half size `size` at distance `distance`.
int covered(int n, double half, double size, double distance) {
  int count = 0;
  for (int i = 0; i < n; ++i) count += std::abs(((i + 0.5) / n * 2.0 - 1.0) * half) <= size / distance;
  return count;
}

int hits_in_row(const Channels& c, int y) {
  int n = 0;
  for (int x = 0; x < c.width; ++x) n += c.hit(x, y);
  return n;
}
int hits_in_column(const Channels& c, int x) {
  int n = 0;
  for (int y = 0; y < c.height; ++y) n += c.hit(x, y);
  return n;
}

}  // namespace

TEST(CliCamera, LookAtAndFovMatchThePinholeGeometry) {
  const auto dir = raio::test::temp_dir("cli-camera");
  const fs::path scene = write_scene(dir, "wide");  // its own camera is overridden
  const std::string base = "render " + scene.string() + " --backend cpu --spp 1 --width 101 --height 101 --aov z,primid -q -o ";
  const double half = std::tan(0.5 * 60.0 * M_PI / 180.0);

  auto r = run_raio(base + (dir / "front.exr").string() + " --look-at 0,0,4,0,0,0 --fov 60");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  Channels c = read_aovs(dir / "front.exr");
  ASSERT_EQ(c.width, 101);
  ASSERT_EQ(c.height, 101);
  EXPECT_NEAR(c.z_at(50, 50), 4.0f, 1e-5f);
  EXPECT_EQ(hits_in_row(c, 50), covered(101, half, kHalfW, 4.0));
  EXPECT_EQ(hits_in_column(c, 50), covered(101, half, kHalfH, 4.0));
  EXPECT_EQ(covered(101, half, kHalfW, 4.0), 43);  // the expectation itself is not degenerate

  // Up = +X: the camera is rolled a quarter turn, the rectangle stands upright in the image.
  r = run_raio(base + (dir / "rolled.exr").string() + " --look-at 0,0,4,0,0,0,1,0,0 --fov 60");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  c = read_aovs(dir / "rolled.exr");
  EXPECT_EQ(hits_in_row(c, 50), covered(101, half, kHalfH, 4.0));
  EXPECT_EQ(hits_in_column(c, 50), covered(101, half, kHalfW, 4.0));

  // From the side and further away: the centre ray still ends at the origin, 5 away.
  r = run_raio(base + (dir / "side.exr").string() + " --look-at 3,0,4,0,0,0 --fov 30");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  c = read_aovs(dir / "side.exr");
  EXPECT_NEAR(c.z_at(50, 50), 5.0f, 1e-5f);

  // --fov alone keeps the scene camera's place (z = 10) and changes only the angle.
  r = run_raio(base + (dir / "fov.exr").string() + " --fov 20");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  c = read_aovs(dir / "fov.exr");
  EXPECT_NEAR(c.z_at(50, 50), 10.0f, 1e-5f);
  EXPECT_EQ(hits_in_column(c, 50), covered(101, std::tan(10.0 * M_PI / 180.0), kHalfH, 10.0));
}

TEST(CliCamera, WidthAloneKeepsTheCameraAspectRatio) {
  const auto dir = raio::test::temp_dir("cli-camera-aspect");
  auto size_of = [](const fs::path& p) {
    auto in = OIIO::ImageInput::open(p.string());
    return in ? std::make_pair(in->spec().width, in->spec().height) : std::make_pair(0, 0);
  };
  const std::string opts = " --backend cpu -q -o ";
  ASSERT_EQ(run_raio("render " + write_scene(dir, "wide").string() + " --width 64" + opts + (dir / "a.png").string()).exit_code, 0);
  EXPECT_EQ(size_of(dir / "a.png"), std::make_pair(64, 32));
  ASSERT_EQ(run_raio("render " + write_scene(dir, "wide").string() + " --width 64 --height 10" + opts + (dir / "b.png").string()).exit_code,
            0);
  EXPECT_EQ(size_of(dir / "b.png"), std::make_pair(64, 10));
  ASSERT_EQ(run_raio("render " + write_scene(dir, "ortho").string() + " --width 60" + opts + (dir / "c.png").string()).exit_code, 0);
  EXPECT_EQ(size_of(dir / "c.png"), std::make_pair(60, 20));  // xmag / ymag = 3
  ASSERT_EQ(run_raio("render " + write_scene(dir, "").string() + " --width 40" + opts + (dir / "d.png").string()).exit_code, 0);
  EXPECT_EQ(size_of(dir / "d.png"), std::make_pair(40, 40));  // auto-framed: square
}

TEST(CliCamera, NonsenseIsAUsageError) {
  const auto dir = raio::test::temp_dir("cli-camera-bad");
  const fs::path out = dir / "x.png";
  const std::string base = "render " + write_scene(dir, "ortho").string() + " --backend cpu -o " + out.string();
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {" --look-at 1,2,3", "has 3 numbers"},
           {" --look-at 0,0,1,0,0,x", "not EX,EY,EZ"},
           {" --look-at 0,0,1,0,0,nan", "not EX,EY,EZ"},
           {" --look-at 0,0,1,0,0,1", "same point"},
           {" --look-at 0,0,1,0,0,0,0,0,5", "up vector"},
           {" --look-at 0,0,1,0,0,0,0,0,0", "up vector"},
           {" --fov 180", "--fov"},
           {" --fov -5", "--fov"},
           {" --fov 40", "orthographic"},
           {" --time-limit -1", "--time-limit"},
           {" --time-limit inf", "--time-limit"},
       }) {
    auto r = run_raio(base + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}
