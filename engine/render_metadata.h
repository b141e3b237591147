// What an image file says about the render that made it (EXR header attributes; PNG text
// chunks for the strings): software and version, samples per pixel reached and asked for,
// seed, render time, devices, why it stopped early, and the camera as pbrt writes it.
#pragma once
#include <glm/glm.hpp>

#include "image_io.h"
#include "renderer.h"

namespace raio {

// World to camera space: the camera at the origin looking down -Z with +Y up (glTF's
// convention, right-handed; pbrt's camera space looks down +Z).
glm::mat4 world_to_camera(const gpu::Camera& c);
// World to NDC: x, y in [0, 1] across the image from its top-left corner (pbrt's NDC), after
// the division by w; z in [0, 1] between near 1e-2 and far 1000 (pbrt's Perspective), or
// the same distances for an orthographic camera.
glm::mat4 world_to_ndc(const gpu::Camera& c, std::uint32_t width, std::uint32_t height);

// Sets: Software "raio VERSION (git REV)", raio:spp (reached), raio:sppRequested, raio:seed,
// renderTimeSeconds, raio:backend, raio:devices, raio:stopped ("" unless stopped early),
// worldToCamera, worldToNDC (m44f, Imath's row-vector convention, as pbrt-v4 writes them).
void set_render_metadata(ImageWriter& w, const RenderJob& job, const FrameStats& stats);

}  // namespace raio
