#include "render_metadata.h"

#include "version.h"

namespace raio {

glm::mat4 world_to_camera(const gpu::Camera& c) {
  const glm::vec3 right = glm::normalize(c.du);
  const glm::vec3 up = -glm::normalize(c.dv);
  const glm::vec3 back = -glm::normalize(c.forward);
  glm::mat4 to_world(glm::vec4(right, 0.0f), glm::vec4(up, 0.0f), glm::vec4(back, 0.0f), glm::vec4(c.eye, 1.0f));
  return glm::inverse(to_world);
}

glm::mat4 world_to_ndc(const gpu::Camera& c, std::uint32_t width, std::uint32_t height) {
  // Half extents of the image: on the plane at distance 1 (perspective) or in world units.
  const float hw = 0.5f * glm::length(c.du) * float(width);
  const float hh = 0.5f * glm::length(c.dv) * float(height);
  constexpr float n = 1e-2f, f = 1000.0f;
  glm::mat4 p(0.0f);  // p[column][row]
  if (c.projection == gpu::RAIO_CAMERA_ORTHOGRAPHIC) {
    p[0][0] = 0.5f / hw;
    p[3][0] = 0.5f;
    p[1][1] = -0.5f / hh;
    p[3][1] = 0.5f;
    p[2][2] = -1.0f / (f - n);
    p[3][2] = -n / (f - n);
    p[3][3] = 1.0f;
  } else {
    // Camera-space depth d = -z is w; u = 0.5 + 0.5 x / (d hw), v = 0.5 - 0.5 y / (d hh).
    p[0][0] = 0.5f / hw;
    p[2][0] = -0.5f;
    p[1][1] = -0.5f / hh;
    p[2][1] = -0.5f;
    p[2][2] = -f / (f - n);
    p[3][2] = -f * n / (f - n);
    p[2][3] = -1.0f;
  }
  return p * world_to_camera(c);
}

void set_render_metadata(ImageWriter& w, const RenderJob& job, const FrameStats& st) {
  w.set_attribute("Software", "raio " + version() + " (git " + git_revision() + ")");
  w.set_attribute("raio:spp", int(st.spp));
  w.set_attribute("raio:sppRequested", int(job.settings.spp));
  w.set_attribute("raio:seed", std::to_string(job.settings.seed));  // a uint32: beyond int's range
  w.set_attribute("renderTimeSeconds", float(st.frame_ms / 1000.0));
  w.set_attribute("raio:backend", st.backend);
  w.set_attribute("raio:devices", st.device);
  w.set_attribute("raio:stopped", st.stopped);
  w.set_attribute("worldToCamera", world_to_camera(job.camera));
  w.set_attribute("worldToNDC", world_to_ndc(job.camera, job.settings.width, job.settings.height));
}

}  // namespace raio
