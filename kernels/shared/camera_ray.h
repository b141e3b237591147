// The paper's ray generation (section 5.4): a pixel maps to p0 + du * x + dv * y.
#ifndef RAIO_CAMERA_RAY_H
#define RAIO_CAMERA_RAY_H
#include "layout.h"

RAIO_NAMESPACE_BEGIN

// px is the film position in pixels, (0,0) the top-left corner of the image.
RAIO_FN void camera_ray(RAIO_IN(Camera) cam, vec2 px, RAIO_OUT(vec3) origin, RAIO_OUT(vec3) dir) {
  vec3 on_plane = cam.p0 + cam.du * px.x + cam.dv * px.y;
  if (cam.projection == RAIO_CAMERA_ORTHOGRAPHIC) {
    origin = on_plane;
    dir = cam.forward;
  } else {
    origin = cam.eye;
    dir = normalize(on_plane - cam.eye);
  }
}

RAIO_NAMESPACE_END
#endif
