// Display transforms for 8-bit outputs: linear radiance (after exposure) to linear display
// values in [0, 1], which the writer then encodes as sRGB. Shared so a GPU presenter could run
// the same formulas; the renderer applies them on the host (engine/image_io.cpp). EXR output
// stays linear and untouched.
#ifndef RAIO_TONEMAP_H
#define RAIO_TONEMAP_H
#include "portable.h"

RAIO_NAMESPACE_BEGIN

RAIO_CONST uint RAIO_TONEMAP_CLAMP = 0u;
RAIO_CONST uint RAIO_TONEMAP_PBR_NEUTRAL = 1u;
RAIO_CONST uint RAIO_TONEMAP_AGX = 2u;

// Khronos PBR Neutral (KhronosGroup/ToneMapping, the glTF ecosystem's choice): colours below
// 0.76 pass unchanged apart from a small toe, highlights compress towards white.
RAIO_FN vec3 tonemap_pbr_neutral(vec3 color) {
  float start_compression = 0.8f - 0.04f;
  float desaturation = 0.15f;
  float x = min(color.x, min(color.y, color.z));
  float offset = (x < 0.08f) ? x - 6.25f * x * x : 0.04f;
  color -= vec3(offset);
  float peak = max(color.x, max(color.y, color.z));
  if (peak < start_compression) return color;
  float d = 1.0f - start_compression;
  float new_peak = 1.0f - d * d / (peak + d - start_compression);
  color *= new_peak / peak;
  float g = 1.0f - 1.0f / (desaturation * (peak - new_peak) + 1.0f);
  return color * (1.0f - g) + vec3(new_peak) * g;
}

// AgX base (Sobotka), in the polynomial fit three.js and Blender 4 viewers use: Rec.709 in,
// Rec.2020 inset, log2 encoding over [-12.47, 4.03] EV, sigmoid fit, outset, 2.2 display.
RAIO_FN vec3 agx_contrast(vec3 x) {
  vec3 x2 = x * x;
  vec3 x4 = x2 * x2;
  return 15.5f * x4 * x2 - 40.14f * x4 * x + 31.96f * x4 - 6.868f * x2 * x + 0.4298f * x2 + 0.1191f * x -
         vec3(0.00232f);
}

RAIO_FN vec3 tonemap_agx(vec3 color) {
  mat3 srgb_to_rec2020 = mat3(vec3(0.6274f, 0.0691f, 0.0164f), vec3(0.3293f, 0.9195f, 0.0880f),
                              vec3(0.0433f, 0.0113f, 0.8956f));
  mat3 rec2020_to_srgb = mat3(vec3(1.6605f, -0.1246f, -0.0182f), vec3(-0.5876f, 1.1329f, -0.1006f),
                              vec3(-0.0728f, -0.0083f, 1.1187f));
  mat3 inset = mat3(vec3(0.856627153315983f, 0.137318972929847f, 0.11189821299995f),
                    vec3(0.0951212405381588f, 0.761241990602591f, 0.0767994186031903f),
                    vec3(0.0482516061458583f, 0.101439036467562f, 0.811302368396859f));
  mat3 outset = mat3(vec3(1.1271005818144368f, -0.1413297634984383f, -0.14132976349843826f),
                     vec3(-0.11060664309660323f, 1.157823702216272f, -0.11060664309660294f),
                     vec3(-0.016493938717834573f, -0.016493938717834257f, 1.2519364065950405f));
  float min_ev = -12.47393f;
  float max_ev = 4.026069f;
  vec3 c = inset * (srgb_to_rec2020 * color);
  c = max(c, vec3(1.0e-10f));
  c = vec3(log2(c.x), log2(c.y), log2(c.z));
  c = clamp((c - vec3(min_ev)) / (max_ev - min_ev), vec3(0.0f), vec3(1.0f));
  c = outset * agx_contrast(c);
  c = max(c, vec3(0.0f));
  c = vec3(pow(c.x, 2.2f), pow(c.y, 2.2f), pow(c.z, 2.2f));
  return clamp(rec2020_to_srgb * c, vec3(0.0f), vec3(1.0f));
}

RAIO_FN vec3 tonemap(vec3 color, uint mode) {
  if (mode == RAIO_TONEMAP_PBR_NEUTRAL) return clamp(tonemap_pbr_neutral(color), vec3(0.0f), vec3(1.0f));
  if (mode == RAIO_TONEMAP_AGX) return tonemap_agx(color);
  return clamp(color, vec3(0.0f), vec3(1.0f));
}

RAIO_NAMESPACE_END
#endif
