// Camera rays and Phong shading against closed forms: ray directions from the pinhole
// geometry, the radiance of a Lambertian plane under a point light (albedo/pi * I cos / d^2),
// the normalized specular lobe, and a shadowed point left with only the ambient term.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "cpu/cpu_backend.h"
#include "engine/camera_setup.h"
#include "shared/stages.h"
#include "support/render_helpers.h"

using namespace raio;

namespace {
constexpr float kPi = 3.14159265358979f;

Scene plane_scene(float half, gpu::Material m) {
  Scene s;
  s.source = "plane";
  s.materials.push_back(m);
  add_triangle(s, {-half, -half, 0}, {half, -half, 0}, {half, half, 0}, 0, nullptr);
  add_triangle(s, {-half, -half, 0}, {half, half, 0}, {-half, half, 0}, 0, nullptr);
  return s;
}

// Orthographic camera straight down the -z axis, covering [-h, h]^2.
CameraDesc top_view(float h) {
  CameraDesc d;
  d.projection = CameraDesc::Projection::orthographic;
  d.xmag = d.ymag = h;
  d.to_world = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 10));
  return d;
}

gpu::Light point_light(glm::vec3 p, float intensity) {
  gpu::Light l{};
  l.type = gpu::RAIO_LIGHT_POINT;
  l.position = p;
  l.intensity = glm::vec3(intensity);
  return l;
}
}  // namespace

TEST(Camera, PerspectiveRaysMatchPinholeGeometry) {
  CameraDesc d;
  d.yfov = glm::radians(60.0f);
  gpu::Camera c = make_camera(d, 200, 100);
  gpu::FrameParams fp{};
  fp.width = 200;
  fp.height = 100;
  fp.spp = 1;
  // Pixel (x, y) centre: direction (tan(fov/2) * aspect * (2(x+.5)/w - 1), tan(fov/2) * (1 - 2(y+.5)/h), -1).
  const float t = std::tan(glm::radians(30.0f));
  for (std::uint32_t px : {0u, 99u, 100u * 50 + 100, 100u * 99 + 199, 1234u}) {
    gpu::RayItem r = gpu::raygen_item(fp, c, px);
    const float x = float(px % 200) + 0.5f, y = float(px / 200) + 0.5f;
    glm::vec3 expect = glm::normalize(glm::vec3(t * 2.0f * (2.0f * x / 200.0f - 1.0f), t * (1.0f - 2.0f * y / 100.0f), -1.0f));
    EXPECT_NEAR(glm::length(r.dir - expect), 0.0f, 1e-6f) << "pixel " << px;
    EXPECT_EQ(r.origin, glm::vec3(0.0f));
  }
}

TEST(Camera, OrthographicRaysAreParallel) {
  CameraDesc d = top_view(2.0f);
  gpu::Camera c = make_camera(d, 4, 4);
  gpu::FrameParams fp{};
  fp.width = fp.height = 4;
  fp.spp = 1;
  for (std::uint32_t px = 0; px < 16; ++px) {
    gpu::RayItem r = gpu::raygen_item(fp, c, px);
    EXPECT_EQ(r.dir, glm::vec3(0, 0, -1));
    EXPECT_NEAR(r.origin.x, -2.0f + (float(px % 4) + 0.5f), 1e-6f);
    EXPECT_NEAR(r.origin.y, 2.0f - (float(px / 4) + 0.5f), 1e-6f);
  }
}

TEST(Phong, LambertianPlaneUnderPointLightMatchesClosedForm) {
  gpu::Material m = default_material();
  m.diffuse = glm::vec3(0.5f, 0.25f, 1.0f);
  Scene s = plane_scene(4.0f, m);
  const float h = 1.5f, intensity = 10.0f;
  s.lights.push_back(point_light({0.3f, -0.2f, h}, intensity));
  s.cameras.push_back(top_view(4.0f));
  RenderSettings rs;
  rs.width = rs.height = 64;
  rs.accel = Accel::list;
  auto cpu = cpu::make_cpu_backend(1);
  RenderResult r = test::render_with(s, *cpu, rs);
  double worst = 0.0;
  for (std::uint32_t y = 0; y < 64; ++y)
    for (std::uint32_t x = 0; x < 64; ++x) {
      const glm::vec2 p(-4.0f + (float(x) + 0.5f) / 8.0f, 4.0f - (float(y) + 0.5f) / 8.0f);
      const glm::vec2 dxy = p - glm::vec2(0.3f, -0.2f);
      const double d2 = double(glm::dot(dxy, dxy)) + double(h) * h;
      // L = albedo / pi * I * cos(theta) / d^2, cos(theta) = h / d.
      const double e = intensity * h / (d2 * std::sqrt(d2));
      for (int c = 0; c < 3; ++c) {
        const double expect = m.diffuse[c] / kPi * e;
        const double got = r.image[y * 64 + x][c];
        worst = std::max(worst, std::abs(got - expect) / expect);
      }
    }
  EXPECT_LT(worst, 2e-5) << "largest relative error over the image";
}

TEST(Phong, SpecularLobeIsEnergyNormalized) {
  // BRDF = kd/pi + ks (s+2)/(2 pi) cos^s(alpha): at the mirror direction alpha = 0.
  gpu::Material m{};
  m.diffuse = glm::vec3(0.2f);
  m.specular = glm::vec3(0.6f);
  m.shininess = 30.0f;
  const glm::vec3 n(0, 0, 1);
  const glm::vec3 wi = glm::normalize(glm::vec3(1, 0, 1));
  const glm::vec3 wo = glm::normalize(glm::vec3(-1, 0, 1));
  const glm::vec3 f = gpu::phong_brdf(m, n, wi, wo);
  EXPECT_NEAR(f.x, 0.2f / kPi + 0.6f * 32.0f / (2.0f * kPi), 1e-5f);
  // Off the mirror direction by angle a the lobe falls as cos^s(a).
  const float a = 0.1f;
  const glm::vec3 wo2(-std::sin(glm::radians(45.0f) + a), 0, std::cos(glm::radians(45.0f) + a));
  const glm::vec3 f2 = gpu::phong_brdf(m, n, wi, wo2);
  EXPECT_NEAR(f2.x, 0.2f / kPi + 0.6f * 32.0f / (2.0f * kPi) * std::pow(std::cos(a), 30.0f), 1e-5f);
  // Integrated over the hemisphere at normal incidence the normalized lobe is <= 1 (it is
  // exactly (s+2)/(s+1) * int cos^s cos = 1 for wi = n); check numerically.
  double sum = 0.0;
  const int N = 400;
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) {
      const double th = (i + 0.5) / N * (kPi / 2), ph = (j + 0.5) / N * 2 * kPi;
      const glm::vec3 w(float(std::sin(th) * std::cos(ph)), float(std::sin(th) * std::sin(ph)), float(std::cos(th)));
      gpu::Material spec{};
      spec.specular = glm::vec3(1.0f);
      spec.shininess = 30.0f;
      sum += gpu::phong_brdf(spec, n, n, w).x * std::cos(th) * std::sin(th) * (kPi / 2 / N) * (2 * kPi / N);
    }
  EXPECT_NEAR(sum, 1.0, 5e-3);
}

TEST(Phong, ShadowedPointKeepsOnlyAmbient) {
  gpu::Material m = default_material();
  m.diffuse = glm::vec3(0.8f);
  m.ambient = glm::vec3(0.5f);
  Scene s = plane_scene(4.0f, m);
  // A small occluder between the light and the plane's centre.
  add_triangle(s, {-0.5f, -0.5f, 1.0f}, {0.5f, -0.5f, 1.0f}, {0.0f, 0.5f, 1.0f}, 0, nullptr);
  s.lights.push_back(point_light({0.0f, 0.0f, 2.0f}, 5.0f));
  CameraDesc cam;  // perspective from above, off-axis so the occluder doesn't hide the centre
  cam.to_world = glm::inverse(glm::lookAt(glm::vec3(3, 0, 6), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0)));
  cam.yfov = glm::radians(30.0f);
  s.cameras.push_back(cam);
  RenderSettings rs;
  rs.width = rs.height = 33;
  rs.ambient = glm::vec3(0.1f);
  rs.aov = true;
  auto cpu = cpu::make_cpu_backend(1);
  RenderResult r = test::render_with(s, *cpu, rs);
  const std::size_t centre = 16 * 33 + 16;
  ASSERT_LE(r.aov[centre].primid, 1u) << "the centre pixel sees the plane";
  EXPECT_NEAR(r.image[centre].x, 0.5f * 0.1f, 1e-7f) << "ambient only";
  // A pixel at the edge of the view is lit: more than ambient.
  ASSERT_LE(r.aov[1 * 33 + 1].primid, 1u);
  EXPECT_GT(r.image[1 * 33 + 1].x, 0.06f);
}
