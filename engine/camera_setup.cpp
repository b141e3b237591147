#include "camera_setup.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "shared/phong.h"

namespace raio {

gpu::Camera make_camera(const CameraDesc& d, std::uint32_t width, std::uint32_t height) {
  const glm::vec3 eye = glm::vec3(d.to_world * glm::vec4(0, 0, 0, 1));
  const glm::vec3 right = glm::normalize(glm::vec3(d.to_world * glm::vec4(1, 0, 0, 0)));
  const glm::vec3 up = glm::normalize(glm::vec3(d.to_world * glm::vec4(0, 1, 0, 0)));
  const glm::vec3 fwd = glm::normalize(glm::vec3(d.to_world * glm::vec4(0, 0, -1, 0)));
  const float aspect = float(width) / float(height);
  gpu::Camera c{};
  c.eye = eye;
  c.forward = fwd;
  float half_h, half_w;
  glm::vec3 centre;
  if (d.projection == CameraDesc::Projection::orthographic) {
    c.projection = gpu::RAIO_CAMERA_ORTHOGRAPHIC;
    half_h = d.ymag;
    half_w = d.ymag * aspect;
    centre = eye;
  } else {
    c.projection = gpu::RAIO_CAMERA_PERSPECTIVE;
    half_h = std::tan(0.5f * d.yfov);
    half_w = half_h * aspect;
    centre = eye + fwd;  // image plane at distance 1
  }
  c.p0 = centre - right * half_w + up * half_h;
  c.du = right * (2.0f * half_w / float(width));
  c.dv = -up * (2.0f * half_h / float(height));
  // The pixel's ray cone (texture LOD): an orthographic pixel is a beam of its own width, a
  // pinhole's spreads by the pixel's angle (one pixel of the image plane at distance 1).
  if (c.projection == gpu::RAIO_CAMERA_ORTHOGRAPHIC) {
    c.cone_width = 2.0f * half_h / float(height);
    c.cone_spread = 0.0f;
  } else {
    c.cone_width = 0.0f;
    c.cone_spread = 2.0f * half_h / float(height);
  }
  return c;
}

CameraDesc auto_frame(const Bounds& b) {
  CameraDesc d;
  d.name = "auto";
  d.yfov = glm::radians(45.0f);
  const glm::vec3 centre = b.valid() ? b.center() : glm::vec3(0.0f);
  const float r = std::max(b.radius(), 1e-3f);
  const float dist = 1.1f * r / std::sin(0.5f * d.yfov);
  const glm::vec3 eye = centre + glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)) * dist;
  // lookAt gives world-to-camera; the description stores camera-to-world.
  d.to_world = glm::inverse(glm::lookAt(eye, centre, glm::vec3(0, 1, 0)));
  return d;
}

gpu::Light default_light(const Bounds& b, const gpu::Camera& cam) {
  const glm::vec3 centre = b.valid() ? b.center() : cam.eye + cam.forward;
  const float r = std::max(b.radius(), 1e-3f);
  const glm::vec3 right = glm::normalize(cam.du);
  const glm::vec3 up = -glm::normalize(cam.dv);
  gpu::Light l{};
  l.type = gpu::RAIO_LIGHT_POINT;
  l.position = cam.eye + (up - right) * r;
  l.direction = glm::normalize(centre - l.position);
  const glm::vec3 d = centre - l.position;
  // Lambertian radiance = albedo / pi * I / d^2: I = pi d^2 gives radiance = albedo.
  l.intensity = glm::vec3(gpu::RAIO_PI * glm::dot(d, d));
  l.range = 0.0f;
  l.cos_inner = 1.0f;
  l.cos_outer = 1.0f;
  return l;
}

}  // namespace raio
