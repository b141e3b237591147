// The AVX2 instance of the CPU traversal: 8-ray frustum packets (cpu_packet.h over Avx2P lanes)
// over the 8-wide layout, and the 8-wide single-ray kernels of cpu_accel_kernels.h for the rays
// no packet takes. They replaced the first 8-ray packets (no frustum test, leaves ray by ray),
// which were 1.4-4.6x slower on this machine (docs/cpu.md). Only this code is
// compiled for AVX2 (a target pragma, so the default build stays portable x86-64); everything it
// includes before the pragma, the shared headers among them, is compiled for the baseline and
// may be inlined into it. cpu_accel.cpp calls it only when the CPU reports AVX2. The policy type
// has internal linkage, so no AVX2 instantiation can be merged into the SSE2 path by the linker.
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
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif

namespace raio::cpu {
namespace {

#include "cpu_simd_avx2.h"

}  // namespace
}  // namespace raio::cpu

#include "cpu_accel_kernels.h"
#include "cpu_packet.h"

namespace raio::cpu {

void intersect_batch_avx2(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                          const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  packet::closest_packets<Avx2P, Avx2V>(a, scene, f, rays, hits, n);
}

void occluded_batch_avx2(const AccelW<8>& a, const gpu::SceneView& scene, const HitFilter& f,
                         const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n, std::size_t stride) {
  packet::any_packets<Avx2P, Avx2V>(a, scene, f, shadows, occluded, n, stride);
}

}  // namespace raio::cpu

#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
