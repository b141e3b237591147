// What an image says about its render (issue 13 point 4): software and version, samples
// reached and asked for, seed, render time, devices, and the camera as pbrt-v4 writes it
// (worldToCamera, worldToNDC), checked against a camera placed by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <OpenImageIO/imageio.h>
#include <glm/glm.hpp>

#include "engine/version.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;

namespace {

glm::mat4 matrix(const OIIO::ImageSpec& spec, const char* name) {
  glm::mat4 m(0.0f);
  const OIIO::ParamValue* p = spec.find_attribute(name, OIIO::TypeMatrix44);
  EXPECT_TRUE(p) << name;
  // Imath's row-vector matrix (p * M) in memory is glm's column-vector one (M * p).
  if (p) std::memcpy(&m[0][0], p->data(), sizeof m);
  return m;
}

glm::vec3 ndc(const glm::mat4& m, glm::vec3 p) {
  const glm::vec4 h = m * glm::vec4(p, 1.0f);
  return glm::vec3(h) / h.w;
}

}  // namespace

TEST(ImageMetadata, ExrCarriesTheRenderAndTheCamera) {
  const auto dir = raio::test::temp_dir("metadata");
  // Square, 90 degrees: at distance 4 the image spans [-4, 4] in x and y.
  auto r = raio::test::run_raio("render paper:f9 --backend cpu --width 32 --height 32 --spp 3 --seed 4000000000 "
                                "--look-at 0,0,4,0,0,0 --fov 90 -q -o " + (dir / "x.exr").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto in = OIIO::ImageInput::open((dir / "x.exr").string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& s = in->spec();
  EXPECT_EQ(s.get_string_attribute("Software"), "raio " + raio::version() + " (git " + raio::git_revision() + ")");
  EXPECT_EQ(s.get_int_attribute("raio:spp"), 3);
  EXPECT_EQ(s.get_int_attribute("raio:sppRequested"), 3);
  EXPECT_EQ(s.get_string_attribute("raio:seed"), "4000000000");
  EXPECT_EQ(s.get_string_attribute("raio:stopped"), "");
  EXPECT_EQ(s.get_string_attribute("raio:backend"), "cpu");
  EXPECT_NE(s.get_string_attribute("raio:devices").find("threads"), std::string::npos);
  const float seconds = s.get_float_attribute("renderTimeSeconds", -1.0f);
  EXPECT_GT(seconds, 0.0f);
  EXPECT_LT(seconds, 10.0f);

  const glm::mat4 w2c = matrix(s, "worldToCamera");
  const glm::vec4 origin = w2c * glm::vec4(0, 0, 0, 1);
  EXPECT_NEAR(origin.x, 0.0f, 1e-6f);
  EXPECT_NEAR(origin.y, 0.0f, 1e-6f);
  EXPECT_NEAR(origin.z, -4.0f, 1e-6f);  // looking down -Z
  const glm::vec4 eye = w2c * glm::vec4(0, 0, 4, 1);
  EXPECT_NEAR(glm::length(glm::vec3(eye)), 0.0f, 1e-6f);

  const glm::mat4 w2n = matrix(s, "worldToNDC");
  const glm::vec3 centre = ndc(w2n, {0, 0, 0});
  EXPECT_NEAR(centre.x, 0.5f, 1e-6f);
  EXPECT_NEAR(centre.y, 0.5f, 1e-6f);
  const glm::vec3 top_left = ndc(w2n, {-4, 4, 0});  // NDC's origin is the image's top-left
  EXPECT_NEAR(top_left.x, 0.0f, 1e-5f);
  EXPECT_NEAR(top_left.y, 0.0f, 1e-5f);
  const glm::vec3 bottom_right = ndc(w2n, {4, -4, 0});
  EXPECT_NEAR(bottom_right.x, 1.0f, 1e-5f);
  EXPECT_NEAR(bottom_right.y, 1.0f, 1e-5f);
  // Depth: pbrt's perspective mapping, 0 at near 1e-2, 1 at far 1000.
  EXPECT_NEAR(ndc(w2n, {0, 0, 4 - 1e-2f}).z, 0.0f, 1e-3f);
  EXPECT_NEAR(ndc(w2n, {0, 0, 4 - 1000.0f}).z, 1.0f, 1e-5f);
}

TEST(ImageMetadata, PngCarriesTheTextFields) {
  const auto dir = raio::test::temp_dir("metadata-png");
  auto r = raio::test::run_raio("render paper:f9 --backend cpu --width 16 --height 16 --spp 2 -q -o " +
                                (dir / "x.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto in = OIIO::ImageInput::open((dir / "x.png").string());
  ASSERT_TRUE(in);
  const std::string software = in->spec().get_string_attribute("Software");
  EXPECT_EQ(software.rfind("raio " + raio::version(), 0), 0u) << software;
  EXPECT_EQ(in->spec().get_string_attribute("raio:backend"), "cpu");
}
