#include "generated_scenes.h"

#include <algorithm>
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

// Value noise on the integer lattice: a hash per lattice point, smoothstep between them.
// Integer hashing keeps the heights the same on every machine (no libm in the lattice).
float lattice(std::int32_t i, std::int32_t j) {
  std::uint32_t h = std::uint32_t(i) * 0x8da6b343u ^ std::uint32_t(j) * 0xd8163841u;
  h ^= h >> 15;
  h *= 0x2c1b3c6du;
  h ^= h >> 12;
  h *= 0x297a2d39u;
  h ^= h >> 15;
  return float(h >> 8) * (2.0f / 16777216.0f) - 1.0f;  // [-1, 1)
}

float value_noise(float x, float z) {
  float fx = std::floor(x), fz = std::floor(z);
  auto i = std::int32_t(fx), j = std::int32_t(fz);
  float sx = x - fx, sz = z - fz;
  sx = sx * sx * (3.0f - 2.0f * sx);
  sz = sz * sz * (3.0f - 2.0f * sz);
  float a = lattice(i, j), b = lattice(i + 1, j), c = lattice(i, j + 1), d = lattice(i + 1, j + 1);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sz;
}

// Ridged multifractal heights (sharp crests, soft valleys) over a broad tilt: hills whose
// crests cast long shadows under a low light, at every scale down to the grid's own.
float terrain_height(float x, float z) {
  float h = 0.0f, amp = 0.8f, freq = 0.15f, weight = 1.0f;
  for (int o = 0; o < 7; ++o) {
    float n = 1.0f - std::fabs(value_noise(x * freq + 17.0f * float(o), z * freq - 5.0f * float(o)));
    n *= n * weight;
    weight = std::min(1.0f, n * 2.0f);
    h += n * amp;
    amp *= 0.45f;
    freq *= 2.1f;
  }
  return h - 0.04f * z;
}

// A k x k-quad heightfield over [-half, half]^2 (2 k^2 triangles), vertices computed once so
// neighbouring triangles share them bit for bit; diagonals alternate like a union-jack grid so
// no direction is favoured.
void add_terrain(Scene& s, std::uint64_t target, float half) {
  auto k = std::max<std::uint32_t>(2, std::uint32_t(std::lround(std::sqrt(double(target) / 2.0))));
  std::vector<glm::vec3> v(std::size_t(k + 1) * (k + 1));
  for (std::uint32_t j = 0; j <= k; ++j)
    for (std::uint32_t i = 0; i <= k; ++i) {
      float x = -half + 2.0f * half * float(i) / float(k);
      float z = -half + 2.0f * half * float(j) / float(k);
      v[std::size_t(j) * (k + 1) + i] = glm::vec3(x, terrain_height(x, z), z);
    }
  auto at = [&](std::uint32_t i, std::uint32_t j) { return v[std::size_t(j) * (k + 1) + i]; };
  for (std::uint32_t j = 0; j < k; ++j)
    for (std::uint32_t i = 0; i < k; ++i) {
      glm::vec3 a = at(i, j), b = at(i + 1, j), c = at(i, j + 1), d = at(i + 1, j + 1);
      // Counter-clockwise seen from above (+y).
      if ((i + j) % 2 == 0) {
        add_triangle(s, a, c, d, 0, nullptr);
        add_triangle(s, a, d, b, 0, nullptr);
      } else {
        add_triangle(s, a, c, b, 0, nullptr);
        add_triangle(s, b, c, d, 0, nullptr);
      }
    }
}

gpu::Material diffuse(glm::vec3 albedo) {
  gpu::Material m = default_material();
  m.diffuse = albedo;
  m.ambient = albedo;
  return m;
}

gpu::Light point_light(glm::vec3 position, glm::vec3 intensity) {
  gpu::Light l{};
  l.type = gpu::RAIO_LIGHT_POINT;
  l.position = position;
  l.direction = {0.0f, -1.0f, 0.0f};
  l.intensity = intensity;
  l.range = 0.0f;
  l.cos_inner = -1.0f;
  l.cos_outer = -1.0f;
  return l;
}

Scene sphere_scene(const std::string& where, std::uint64_t n) {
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

  s.lights.push_back(point_light({3.0f, 5.0f, 3.0f}, glm::vec3(40.0f)));
  return s;
}

// gen:terrain:N: a heightfield of about N triangles lit by two point lights, one high and one
// low on the horizon (its shadow rays graze the hills for their whole length: the case that
// one-light scenes never show).
Scene terrain_scene(const std::string& where, std::uint64_t n) {
  Scene s;
  s.source = where;
  s.materials = {diffuse({0.55f, 0.5f, 0.42f})};
  s.triangles.reserve(n + 2);
  add_terrain(s, n, 10.0f);
  CameraDesc cam;
  cam.name = "generated";
  cam.yfov = 0.75f;
  glm::vec3 eye(0.0f, 6.5f, 13.5f), target(0.0f, 0.4f, -1.5f);
  cam.to_world = glm::inverse(glm::lookAt(eye, target, glm::vec3(0, 1, 0)));
  s.cameras.push_back(cam);
  s.lights.push_back(point_light({9.0f, 10.0f, 7.0f}, glm::vec3(260.0f, 270.0f, 300.0f)));
  s.lights.push_back(point_light({-17.0f, 1.8f, -5.0f}, glm::vec3(1800.0f, 1100.0f, 560.0f)));
  return s;
}

}  // namespace

bool is_generated_scene(std::string_view spec) { return spec.substr(0, 4) == "gen:"; }

Scene generate_scene(std::string_view spec) {
  std::string where(spec);
  if (!is_generated_scene(spec)) throw Error(where, "not a generated scene (expected gen:SHAPE:N)");
  std::string_view rest = spec.substr(4);
  auto colon = rest.find(':');
  if (colon == std::string_view::npos) throw Error(where, "expected gen:sphere:N or gen:terrain:N");
  std::string_view shape = rest.substr(0, colon), count = rest.substr(colon + 1);
  if (shape != "sphere" && shape != "terrain")
    throw Error(where, "unknown generated shape '" + std::string(shape) + "' (known: sphere, terrain)");
  std::uint64_t n = 0;
  auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), n);
  if (ec != std::errc() || end != count.data() + count.size() || count.empty())
    throw Error(where, "triangle count '" + std::string(count) + "' is not a whole number");
  if (n < 8 || n > kMaxGeneratedTriangles)
    throw Error(where, "triangle count " + std::string(count) + " is outside [8, " +
                           std::to_string(kMaxGeneratedTriangles) + "]");
  return shape == "sphere" ? sphere_scene(where, n) : terrain_scene(where, n);
}

}  // namespace raio
