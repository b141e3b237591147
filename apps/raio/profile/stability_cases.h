// The known failure cases of ray/triangle intersection and secondary rays, as small generated
// scenes whose every pixel must hit a lit, flat (or nearly flat) surface. Rendered on any
// backend with the primid AOV, they give failure counts:
//   holes       pixels whose camera ray found no triangle, though the mesh covers the view;
//   double hits pixels whose ray more than one triangle of a single-layer mesh reports (the
//               C++ shared test over a ray set, not a backend: backends keep the closest hit);
//   acne        hit pixels darker than half the case's median (a shadow ray that hit its own
//               surface) or, on a mirror, brighter than 1.25x (a reflection ray that did);
//   drift       largest relative depth error (far cases) or relative change of a pixel's mean
//               after very many samples accumulated in float.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "engine/renderer.h"
#include "engine/scene.h"

namespace raio {

struct StabilityCase {
  std::string name;
  std::string description;
  Scene scene;
  RenderSettings settings;       // aov on; spp 1 (pixel centres) except accumulation
  bool single_layer = true;      // double hits are a failure (false: two coplanar layers)
  bool mirror = false;           // acne also when brighter than 1.25x the median
  double expected_depth = 0.0;   // > 0: drift = max |depth - expected| / expected
  bool accumulation = false;     // drift compares with a 1-sample render of the same case
};

struct StabilityCounts {
  std::size_t pixels = 0;
  std::size_t holes = 0;
  long long double_hits = -1;  // -1: not meaningful for the case
  std::size_t acne = 0;
  double drift = 0.0;
};

// side: image width and height in pixels (at least 8). accumulation_spp: samples of the
// float-accumulation case.
std::vector<StabilityCase> stability_cases(std::uint32_t side, std::uint32_t accumulation_spp);

// From a render of the case (aov on) and, for the accumulation case, a 1-sample render.
StabilityCounts evaluate_stability(const StabilityCase& c, const RenderResult& r, const RenderResult* one_sample);

// Pixels whose centre ray more than one triangle reports, by the shared C++ test of
// job.settings.method over every triangle (brute force).
std::size_t count_double_hits(const RenderJob& job);

}  // namespace raio
