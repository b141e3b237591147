#include "camera_override.h"

#include <cmath>
#include <cstdlib>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "error.h"

namespace raio {

CameraOverride parse_look_at(const std::string& text) {
  std::vector<float> v;
  std::size_t at = 0;
  while (true) {
    const std::size_t comma = text.find(',', at);
    const std::string part = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    char* end = nullptr;
    const float f = std::strtof(part.c_str(), &end);
    if (part.empty() || end != part.c_str() + part.size() || !std::isfinite(f))
      throw UsageError("--look-at", "'" + text + "' is not EX,EY,EZ,TX,TY,TZ[,UX,UY,UZ] (finite numbers)");
    v.push_back(f);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (v.size() != 6 && v.size() != 9)
    throw UsageError("--look-at", "'" + text + "' has " + std::to_string(v.size()) +
                                      " numbers; EX,EY,EZ,TX,TY,TZ[,UX,UY,UZ] has 6 or 9");
  CameraOverride o;
  o.look_at = true;
  o.eye = {v[0], v[1], v[2]};
  o.target = {v[3], v[4], v[5]};
  if (v.size() == 9) o.up = {v[6], v[7], v[8]};
  validate(o);
  return o;
}

void validate(const CameraOverride& o) {
  if (o.fov_deg != 0.0f && !(o.fov_deg > 0.0f && o.fov_deg < 180.0f))
    throw UsageError("--fov", std::to_string(o.fov_deg) + " degrees is out of range (0 < fov < 180)");
  if (!o.look_at) return;
  const glm::vec3 d = o.target - o.eye;
  auto finite = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite(o.eye) || !finite(o.target) || !finite(o.up)) throw UsageError("--look-at", "must be finite numbers");
  if (glm::length(d) <= 0.0f) throw UsageError("--look-at", "the eye and the target are the same point");
  const float up_len = glm::length(o.up);
  if (!(up_len > 0.0f) || glm::length(glm::cross(d / glm::length(d), o.up / up_len)) < 1e-6f)
    throw UsageError("--look-at", "the up vector is zero or along the view direction");
}

CameraDesc apply_camera_override(CameraDesc desc, const CameraOverride& o) {
  validate(o);
  if (o.look_at) {
    // lookAt gives world-to-camera with the camera looking down -Z, +Y up: glTF's convention.
    desc.to_world = glm::inverse(glm::lookAt(o.eye, o.target, o.up));
    desc.name = "--look-at";
  }
  if (o.fov_deg > 0.0f) {
    if (desc.projection == CameraDesc::Projection::orthographic)
      throw UsageError("--fov", "camera '" + desc.name + "' is orthographic: it has no field of view");
    desc.yfov = glm::radians(o.fov_deg);
  }
  return desc;
}

std::uint32_t height_for_width(const CameraDesc& desc, std::uint32_t width) {
  float aspect = desc.aspect;
  if (desc.projection == CameraDesc::Projection::orthographic && desc.ymag > 0.0f) aspect = desc.xmag / desc.ymag;
  if (!(aspect > 0.0f) || !std::isfinite(aspect)) return width;
  return std::max<std::uint32_t>(1, std::uint32_t(std::lround(double(width) / double(aspect))));
}

std::uint32_t height_for_width(const Scene& scene, int camera, std::uint32_t width) {
  if (camera >= 0 && std::size_t(camera) < scene.cameras.size()) return height_for_width(scene.cameras[std::size_t(camera)], width);
  if (camera < 0 && !scene.cameras.empty()) return height_for_width(scene.cameras.front(), width);
  return width;
}

}  // namespace raio
