// glTF cameras and KHR_lights_punctual lights, placed by their node's world matrix. Lights
// keep the extension's units (candela for point and spot, lux for directional).
#include <cmath>
#include <numbers>
#include <string>

#include "gltf_internal.h"

namespace raio::gltf {

namespace {

// The node's placement as the renderer keeps it (float); a far-away node overflows.
glm::mat4 float_matrix(const glm::dmat4& m, const std::string& label) {
  glm::mat4 out;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c][r] = to_float(m[c][r], label + " world matrix entry");
  return out;
}

}  // namespace

CameraDesc map_camera(const tinygltf::Camera& cam, int index, const glm::dmat4& world) {
  const std::string label = "camera " + std::to_string(index);
  CameraDesc c;
  c.to_world = float_matrix(world, label);
  c.name = cam.name;
  if (cam.type == "perspective") {
    c.projection = CameraDesc::Projection::perspective;
    const double yfov = cam.perspective.yfov;
    if (!(yfov > 0.0 && yfov < std::numbers::pi)) fail(label + " has yfov " + std::to_string(yfov) +
                                             "; it must lie in (0, pi)");
    c.yfov = static_cast<float>(yfov);
    const double aspect = cam.perspective.aspectRatio;
    if (!(aspect >= 0.0) || !std::isfinite(aspect))
      fail(label + " has a negative or non-finite aspectRatio");
    c.aspect = to_float(aspect, label + " aspectRatio");  // 0 (absent): the image's aspect ratio
  } else if (cam.type == "orthographic") {
    c.projection = CameraDesc::Projection::orthographic;
    const double xm = cam.orthographic.xmag, ym = cam.orthographic.ymag;
    if (!(xm != 0.0 && ym != 0.0 && std::isfinite(xm) && std::isfinite(ym)))
      fail(label + " needs non-zero finite xmag and ymag");
    // A negative magnification would mirror the image; glTF says it must not be zero only.
    c.xmag = to_float(std::abs(xm), label + " xmag");
    c.ymag = to_float(std::abs(ym), label + " ymag");
  } else {
    fail(label + " has unknown type '" + cam.type + "'");
  }
  return c;
}

gpu::Light map_light(const tinygltf::Light& light, int index, const glm::dmat4& world) {
  const std::string label = "light " + std::to_string(index);
  gpu::Light l{};
  glm::dvec3 color(1.0);
  if (!light.color.empty()) {
    if (light.color.size() != 3) fail(label + " color must have 3 numbers");
    color = glm::dvec3(light.color[0], light.color[1], light.color[2]);
    for (int i = 0; i < 3; ++i) to_float(color[i], label + " color");
  }
  if (!std::isfinite(light.intensity) || light.intensity < 0.0)
    fail(label + " has a negative or non-finite intensity");
  to_float(light.intensity, label + " intensity");
  for (int i = 0; i < 3; ++i) l.intensity[i] = to_float(color[i] * light.intensity, label + " color x intensity");
  const glm::mat4 placed = float_matrix(world, label);
  l.position = glm::vec3(placed[3]);
  // The extension's lights shine down their node's local -Z.
  glm::dvec3 dir = glm::dmat3(world) * glm::dvec3(0.0, 0.0, -1.0);
  const double len = glm::length(dir);
  l.direction = len > 0.0 ? glm::vec3(dir / len) : glm::vec3(0.0f, 0.0f, -1.0f);
  l.range = light.range > 0.0 && std::isfinite(light.range) ? to_float(light.range, label + " range") : 0.0f;
  // No cone: every direction is inside (the shader never reads these for non-spot lights).
  l.cos_inner = -1.0f;
  l.cos_outer = -1.0f;
  if (light.type == "point") {
    l.type = gpu::RAIO_LIGHT_POINT;
  } else if (light.type == "spot") {
    l.type = gpu::RAIO_LIGHT_SPOT;
    l.cos_inner = static_cast<float>(std::cos(light.spot.innerConeAngle));
    l.cos_outer = static_cast<float>(std::cos(light.spot.outerConeAngle));
  } else if (light.type == "directional") {
    l.type = gpu::RAIO_LIGHT_DIRECTIONAL;
    l.range = 0.0f;  // the extension gives directional lights no range
  } else {
    fail(label + " has unknown type '" + light.type + "'");
  }
  return l;
}

}  // namespace raio::gltf
