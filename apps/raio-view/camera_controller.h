// The interactive camera: orbit/pan/zoom about a target point and WASD fly, over the scene's
// own camera description. Until the user moves, it hands back the scene's camera unchanged
// (roll and all), so an untouched preview renders exactly what `raio render` renders.
#pragma once
#include <glm/glm.hpp>

#include "engine/scene.h"

namespace raio::view {

class CameraController {
 public:
  // `home` is the camera R returns to; `bounds` set the orbit target and the speeds.
  void reset(const CameraDesc& home, const Bounds& bounds);
  void reset() { reset(home_, bounds_); }

  // Mouse motion in pixels, as a fraction of the window height (so speeds do not depend on it).
  void orbit(float dx, float dy);
  void pan(float dx, float dy);
  void zoom(float wheel_steps);
  // Moves eye and target together; `along` is (right, up, forward) in scene radii.
  void fly(const glm::vec3& along);

  CameraDesc desc() const;
  bool moved() const { return moved_; }
  float radius() const { return radius_; }

 private:
  glm::vec3 forward() const;
  CameraDesc home_;
  Bounds bounds_;
  glm::vec3 target_{0.0f};
  float distance_ = 1.0f;
  float home_distance_ = 1.0f;
  float yaw_ = 0.0f;    // about +Y, 0 looks down -Z
  float pitch_ = 0.0f;  // radians, + looks up
  float radius_ = 1.0f;
  bool moved_ = false;
};

}  // namespace raio::view
