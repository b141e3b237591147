// The paper's ray generation (section 5.4): a pixel maps to p0 + du * x + dv * y.
#ifndef RAIO_CAMERA_RAY_H
#define RAIO_CAMERA_RAY_H
#include "layout.h"
#include "shading.h"

RAIO_NAMESPACE_BEGIN

// px is the film position in pixels, (0,0) the top-left corner of the image. The formula,
// written over lane types, is shading.h's camera_ray_at.
RAIO_FN void camera_ray(RAIO_IN(Camera) cam, vec2 px, RAIO_OUT(vec3) origin, RAIO_OUT(vec3) dir) {
  camera_ray_at(cam, px.x, px.y, origin, dir);
}

RAIO_NAMESPACE_END
#endif
