// The paper's Phong model (section 5.3: ambient, diffuse, specular, shininess) in radiometric
// form, so a diffuse scene under point lights has exactly the radiance of a physically based
// renderer's direct lighting:
//   f(wi, wo) = kd / pi + ks (s + 2) / (2 pi) max(0, dot(reflect(-wi, n), wo))^s
//   Lo = f E cos(theta_i),   E = I / d^2 for a point light of I candela.
#ifndef RAIO_PHONG_H
#define RAIO_PHONG_H
#include "exact_pow.h"
#include "layout.h"

RAIO_NAMESPACE_BEGIN

RAIO_CONST float RAIO_PI = 3.14159265358979f;

// phong_brdf and light_incident, written over lane types, are in shading.h.

RAIO_NAMESPACE_END
#endif
