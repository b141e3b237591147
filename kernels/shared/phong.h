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

// wi: towards the light, wo: towards the viewer, n: unit shading normal; all unit length.
RAIO_FN vec3 phong_brdf(RAIO_IN(Material) m, vec3 n, vec3 wi, vec3 wo) {
  vec3 f = m.diffuse * (1.0f / RAIO_PI);
  float c = dot(reflect(-wi, n), wo);
  if (c > 0.0f && (m.specular.x > 0.0f || m.specular.y > 0.0f || m.specular.z > 0.0f)) {
    float s = m.shininess;
    // The paper skips pow() at shininess 1, and so do we: c^1 is c exactly.
    f += m.specular * ((s + 2.0f) / (2.0f * RAIO_PI) * (s == 1.0f ? c : exact_pow(c, s)));
  }
  return f;
}

// Incident light at p: direction towards the light, distance to it (RAIO far for
// directional lights) and irradiance on a surface facing it (before the cosine).
RAIO_FN vec3 light_incident(RAIO_IN(Light) l, vec3 p, RAIO_OUT(vec3) wi, RAIO_OUT(float) dist) {
  if (l.type == RAIO_LIGHT_DIRECTIONAL) {
    wi = -l.direction;
    dist = 3.0e38f;
    return l.intensity;
  }
  vec3 d = l.position - p;
  float d2 = dot(d, d);
  dist = sqrt(d2);
  wi = d / dist;
  float atten = 1.0f / d2;
  if (l.range > 0.0f) {
    // KHR_lights_punctual's recommended window: smooth cut-off at range.
    float r = dist / l.range;
    float r4 = r * r * r * r;
    atten *= clamp(1.0f - r4, 0.0f, 1.0f);
  }
  if (l.type == RAIO_LIGHT_SPOT) {
    float cd = dot(l.direction, -wi);
    float t = clamp((cd - l.cos_outer) / max(l.cos_inner - l.cos_outer, 1e-4f), 0.0f, 1.0f);
    atten *= t * t;
  }
  return l.intensity * atten;
}

RAIO_NAMESPACE_END
#endif
