#include "camera_controller.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace raio::view {
namespace {
constexpr float kMaxPitch = 1.55f;  // just short of straight up/down, where lookAt degenerates
}

void CameraController::reset(const CameraDesc& home, const Bounds& bounds) {
  home_ = home;
  bounds_ = bounds;
  radius_ = std::max(bounds.radius(), 1e-3f);
  const glm::vec3 eye = glm::vec3(home.to_world * glm::vec4(0, 0, 0, 1));
  const glm::vec3 fwd = glm::normalize(glm::vec3(home.to_world * glm::vec4(0, 0, -1, 0)));
  // Orbit about the point on the view axis nearest the scene centre (the centre itself when
  // the camera looks at it); fall back to one radius ahead when the scene is behind.
  const glm::vec3 centre = bounds.valid() ? bounds.center() : eye + fwd;
  const float along = glm::dot(centre - eye, fwd);
  distance_ = along > 1e-4f * radius_ ? along : radius_;
  home_distance_ = distance_;
  target_ = eye + fwd * distance_;
  pitch_ = std::asin(std::clamp(fwd.y, -1.0f, 1.0f));
  pitch_ = std::clamp(pitch_, -kMaxPitch, kMaxPitch);
  yaw_ = std::atan2(fwd.x, -fwd.z);
  moved_ = false;
}

glm::vec3 CameraController::forward() const {
  return {std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), -std::cos(pitch_) * std::cos(yaw_)};
}

void CameraController::orbit(float dx, float dy) {
  yaw_ += 3.0f * dx;
  pitch_ = std::clamp(pitch_ - 3.0f * dy, -kMaxPitch, kMaxPitch);
  moved_ = true;
}

void CameraController::pan(float dx, float dy) {
  const glm::vec3 f = forward();
  const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
  const glm::vec3 up = glm::cross(right, f);
  // One window height of mouse travel moves the target by the visible height at its depth.
  const float scale = 2.0f * distance_ * std::tan(0.5f * home_.yfov);
  target_ += (-dx * right + dy * up) * scale;
  moved_ = true;
}

void CameraController::zoom(float steps) {
  distance_ = std::clamp(distance_ * std::pow(0.9f, steps), 1e-3f * radius_, 1e3f * radius_);
  moved_ = true;
}

void CameraController::fly(const glm::vec3& along) {
  const glm::vec3 f = forward();
  const glm::vec3 right = glm::normalize(glm::cross(f, glm::vec3(0, 1, 0)));
  target_ += (along.x * right + along.y * glm::vec3(0, 1, 0) + along.z * f) * radius_;
  moved_ = true;
}

CameraDesc CameraController::desc() const {
  if (!moved_) return home_;
  CameraDesc d = home_;
  const glm::vec3 eye = target_ - forward() * distance_;
  d.to_world = glm::inverse(glm::lookAt(eye, target_, glm::vec3(0, 1, 0)));
  if (d.projection == CameraDesc::Projection::orthographic) {
    // Zoom of an orthographic camera scales its extent, not the distance.
    const float s = distance_ / home_distance_;
    d.xmag *= s;
    d.ymag *= s;
  }
  return d;
}

}  // namespace raio::view
