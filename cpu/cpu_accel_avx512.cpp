// The AVX-512 instance of the CPU traversal: 16-ray packets (cpu_packet.h, Avx512P lanes) over
// the 8-wide layout (nodes and triangle groups through Avx2V, compiled here for this target),
// and the 8-wide single-ray kernels for the rays no packet takes. Only this file is compiled for
// AVX-512 (a target pragma); everything included before the pragma (the shared headers, the
// standard library) is compiled for the baseline. cpu_accel.cpp calls it only when the CPU
// reports AVX-512 F; the policy types have internal linkage, so no instantiation can be merged
// into another path by the linker.
#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <memory>

#include "cpu_accel_layout.h"
#include "kernels/shared/traverse.h"

// Clang ignores GCC's target pragma; its own form gives every function defined below the
// target attribute, so nothing else in the build (and no inline function the linker could
// pick) is compiled for this ISA.
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2,avx512f,avx512vl,avx512dq,avx512bw"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2,avx512f,avx512vl,avx512dq,avx512bw")
#endif
// GCC 12's avx512fintrin.h builds min/max/... from _mm512_undefined_ps(), which it then reports
// as "(may be) used uninitialized" wherever they are inlined (GCC bug 105593): not our code.
#pragma GCC diagnostic push
#if !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#pragma GCC diagnostic ignored "-Wuninitialized"

namespace raio::cpu {
namespace {

#include "cpu_simd_avx2.h"
#include "cpu_simd_avx512.h"

}  // namespace
}  // namespace raio::cpu

#include "cpu_accel_kernels.h"
#include "cpu_packet.h"

namespace raio::cpu {

void intersect_batch_avx512(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                            const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  packet::closest_packets<Avx512P, Avx2V>(a, scene, f, rays, hits, n);
}

void occluded_batch_avx512(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n, std::size_t stride) {
  packet::any_packets<Avx512P, Avx2V>(a, scene, f, shadows, occluded, n, stride);
}

}  // namespace raio::cpu

#pragma GCC diagnostic pop
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
