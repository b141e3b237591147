// The shade stage 8 items at a time on AVX2 (cpu_shade_lanes.h over Avx2P). Only this file is compiled for
// AVX2 (a target pragma); shading.h is included a second time below, inside this file's own
// namespace, for the lane types; everything included before the pragma stays baseline code.
#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cpu_shade.h"
#include "kernels/shared/stages.h"

// Clang ignores GCC's target pragma; its own form gives every function defined below the
// target attribute, so nothing else in the build (and no inline function the linker could
// pick) is compiled for this ISA.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
// GCC 12's intrinsic headers build some operations from _mm*_undefined_*(), which it then reports
// as "(may be) used uninitialized" wherever they are inlined (GCC bug 105593): not our code.
#pragma GCC diagnostic push
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace raio::cpu {
namespace {

#include "cpu_simd_avx2.h"
using P = Avx2P;
#include "cpu_lanes.h"

}  // namespace
}  // namespace raio::cpu

namespace raio::gpu {
namespace {
namespace lanes {

using lane_float = raio::cpu::LaneFloat;
using lane_int = raio::cpu::LaneInt;
using lane_uint = raio::cpu::LaneUint;
using lane_bool = raio::cpu::LaneBool;
using lane_vec3 = raio::cpu::LaneVec3;
#define RAIO_SHADING_LANES
#include "kernels/shared/shading.h"
#undef RAIO_SHADING_LANES

}  // namespace lanes
}  // namespace
}  // namespace raio::gpu

#include "cpu_shade_lanes.h"

namespace raio::cpu {

std::size_t shade_batch_avx2(const gpu::SceneView& scene, const gpu::FrameParams& fp, const gpu::RayItem* rays,
                             const gpu::HitItem* hits, std::size_t n, const ShadeTargets& t) {
  return shade_lanes(scene, fp, rays, hits, n, t);
}

void raygen_batch_avx2(const gpu::FrameParams& fp, const gpu::Camera& cam, std::uint32_t first, std::size_t n,
                       gpu::RayItem* out) {
  raygen_lanes(fp, cam, first, n, out);
}

}  // namespace raio::cpu

#pragma GCC diagnostic pop
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
