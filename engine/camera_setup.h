// From a scene's camera description (or none) to the kernels' Camera for an image size.
#pragma once
#include <cstdint>

#include "scene.h"
#include "shared/layout.h"

namespace raio {

// The image's aspect ratio wins over the file's (as in Blender's output settings): yfov (or
// ymag) is kept and the horizontal extent follows the image.
gpu::Camera make_camera(const CameraDesc& desc, std::uint32_t width, std::uint32_t height);

// A perspective camera looking at the bounds' centre from the front and slightly above, far
// enough that the bounding sphere fits the vertical field of view.
CameraDesc auto_frame(const Bounds& bounds);

// The light used when a scene has none: a point light above and to the left of the camera,
// bright enough that a white diffuse surface at the scene centre has radiance about 1.
gpu::Light default_light(const Bounds& bounds, const gpu::Camera& camera);

}  // namespace raio
