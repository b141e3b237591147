#include "generated_scenes.h"

#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "engine/error.h"

namespace raio {
namespace {

// Smooth deterministic bumps (a few product-of-sines octaves) so the sphere is not convex
// and neighbouring triangles are not coplanar; amplitude about 10% of the radius.
float bumps(float theta, float phi) {
  return 0.06f * std::sin(5.0f * theta) * std::cos(7.0f * phi) +
         0.03f * std::sin(13.0f * theta + 1.0f) * std::sin(11.0f * phi) +
         0.015f * std::cos(29.0f * theta) * std::sin(31.0f * phi + 2.0f);
}

void add_sphere(Scene& s, std::uint64_t target, glm::vec3 center, float radius) {
  // rings R, segments 2R: pole fans and quads give 4 R (R - 1) triangles.
  std::uint32_t rings = std::max<std::uint32_t>(
      3, std::uint32_t(std::lround((1.0 + std::sqrt(1.0 + double(target))) / 2.0)));
  std::uint32_t segs = 2 * rings;
  const float pi = 3.14159265358979f;
  auto point = [&](std::uint32_t ring, std::uint32_t seg) {
    float theta = pi * float(ring) / float(rings);
    float phi = 2.0f * pi * float(seg % segs) / float(segs);
    float r = radius * (1.0f + bumps(theta, phi));
    if (ring == 0) return center + glm::vec3(0, radius * (1.0f + bumps(0, 0)), 0);
    if (ring == rings) return center - glm::vec3(0, radius * (1.0f + bumps(pi, 0)), 0);
    return center + r * glm::vec3(std::sin(theta) * std::cos(phi), std::cos(theta),
                                  std::sin(theta) * std::sin(phi));
  };
  // Vertices once per (ring, seg) so neighbours share bit-identical positions.
  std::vector<glm::vec3> v((rings + 1) * segs);
  for (std::uint32_t r = 0; r <= rings; ++r)
    for (std::uint32_t k = 0; k < segs; ++k) v[r * segs + k] = point(r, k);
  auto at = [&](std::uint32_t r, std::uint32_t k) { return v[r * segs + (k % segs)]; };
  for (std::uint32_t r = 0; r < rings; ++r)
    for (std::uint32_t k = 0; k < segs; ++k) {
      glm::vec3 a = at(r, k), b = at(r, k + 1), c = at(r + 1, k), d = at(r + 1, k + 1);
      if (r != 0) add_triangle(s, a, b, d, 0, nullptr);
      if (r != rings - 1) add_triangle(s, a, d, c, 0, nullptr);
    }
}

gpu::Material diffuse(glm::vec3 albedo) {
  gpu::Material m = default_material();
  m.diffuse = albedo;
  m.ambient = albedo;
  return m;
}

}  // namespace

bool is_generated_scene(std::string_view spec) { return spec.substr(0, 4) == "gen:"; }

Scene generate_scene(std::string_view spec) {
  std::string where(spec);
  if (!is_generated_scene(spec)) throw Error(where, "not a generated scene (expected gen:SHAPE:N)");
  std::string_view rest = spec.substr(4);
  auto colon = rest.find(':');
  if (colon == std::string_view::npos) throw Error(where, "expected gen:sphere:N");
  std::string_view shape = rest.substr(0, colon), count = rest.substr(colon + 1);
  if (shape != "sphere") throw Error(where, "unknown generated shape '" + std::string(shape) + "' (known: sphere)");
  std::uint64_t n = 0;
  auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
  if (ec != std::errc() || end != count.data() + count.size() || count.empty())
    throw Error(where, "triangle count '" + std::string(count) + "' is not a whole number");
  if (n < 8 || n > kMaxGeneratedTriangles)
    throw Error(where, "triangle count " + std::string(count) + " is outside [8, " +
                           std::to_string(kMaxGeneratedTriangles) + "]");

  Scene s;
  s.source = where;
  s.materials = {diffuse({0.75f, 0.55f, 0.4f}), diffuse({0.6f, 0.6f, 0.6f})};
  s.triangles.reserve(n + 2);
  add_sphere(s, n, {0.0f, 1.2f, 0.0f}, 1.0f);
  // Ground quad at y = 0.
  const float g = 6.0f;
  glm::vec3 q0(-g, 0, -g), q1(g, 0, -g), q2(g, 0, g), q3(-g, 0, g);
  add_triangle(s, q0, q2, q1, 1, nullptr);
  add_triangle(s, q0, q3, q2, 1, nullptr);

  CameraDesc cam;
  cam.name = "generated";
  cam.yfov = 0.7f;
  glm::vec3 eye(0.0f, 2.0f, 4.2f), target(0.0f, 1.1f, 0.0f);
  cam.to_world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0)));
  s.cameras.push_back(cam);

  gpu::Light l{};
  l.type = gpu::RAIO_LIGHT_POINT;
  l.position = {3.0f, 5.0f, 3.0f};
  l.direction = {0.0f, -1.0f, 0.0f};
  l.intensity = glm::vec3(40.0f);
  l.range = 0.0f;
  l.cos_inner = -1.0f;
  l.cos_outer = -1.0f;
  s.lights.push_back(l);
  return s;
}

}  // namespace raio
