// The camera from the command line (pbrt's LookAt, Mitsuba's lookat): --look-at eye, target
// and up replace the chosen camera's placement, --fov its vertical field of view (the glTF
// yfov a scene's own camera has), and --width alone gives a height that keeps the camera's
// aspect ratio.
#pragma once
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "scene.h"

namespace raio {

struct CameraOverride {
  bool look_at = false;
  glm::vec3 eye{0.0f}, target{0.0f, 0.0f, -1.0f}, up{0.0f, 1.0f, 0.0f};
  float fov_deg = 0.0f;  // vertical; 0: the camera's own
  bool any() const { return look_at || fov_deg > 0.0f; }
};

// "EX,EY,EZ,TX,TY,TZ[,UX,UY,UZ]" (up defaults to +Y). Throws raio::UsageError("--look-at")
// for anything else: not 6 or 9 finite numbers, eye == target, up along the view direction.
CameraOverride parse_look_at(const std::string& text);
// Throws raio::UsageError("--fov") outside (0, 180) degrees, and for a look-at that
// validates no more (built by hand, as the Python module does).
void validate(const CameraOverride& o);

// The description with the override applied; --fov on an orthographic camera is refused
// (it has no field of view), and --look-at keeps its magnification.
CameraDesc apply_camera_override(CameraDesc desc, const CameraOverride& o);

// The image height for `width` that keeps the aspect ratio of `desc` (its own aspect, or
// xmag/ymag for an orthographic camera); square when the camera has none.
std::uint32_t height_for_width(const CameraDesc& desc, std::uint32_t width);
// The same for the camera a render of `scene` would use (index `camera`, -1: the first; a
// scene without cameras is auto-framed, square). An index out of range is make_render_job's
// error; here it gives `width`.
std::uint32_t height_for_width(const Scene& scene, int camera, std::uint32_t width);

}  // namespace raio
