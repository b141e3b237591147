// The AVX2 instance of cpu_accel_kernels.h: 8-wide nodes and triangle groups. Only this code is
// compiled for AVX2 (a target pragma, so the default build stays portable x86-64); everything it
// includes before the pragma, the shared headers among them, is compiled for the baseline and
// may be inlined into it. cpu_accel.cpp calls it only when the CPU reports AVX2. The policy type
// has internal linkage, so no AVX2 instantiation can be merged into the SSE2 path by the linker.
#include <immintrin.h>

#include "cpu_accel_layout.h"
#include "kernels/shared/traverse.h"

#pragma GCC push_options
#pragma GCC target("avx2")

namespace raio::cpu {
namespace {

struct Avx2V {
  using R = __m256;
  static constexpr int W = 8;
  static R load(const float* p) { return _mm256_load_ps(p); }
  static void store(float* p, R a) { _mm256_store_ps(p, a); }
  static R set1(float x) { return _mm256_set1_ps(x); }
  static R zero() { return _mm256_setzero_ps(); }
  static R add(R a, R b) { return _mm256_add_ps(a, b); }
  static R sub(R a, R b) { return _mm256_sub_ps(a, b); }
  static R mul(R a, R b) { return _mm256_mul_ps(a, b); }
  static R div(R a, R b) { return _mm256_div_ps(a, b); }
  static R min(R a, R b) { return _mm256_min_ps(a, b); }  // SSE's semantics: b on ties and NaN
  static R max(R a, R b) { return _mm256_max_ps(a, b); }
  // Ordered, quiet: false on NaN, like SSE's cmplt/cmple and C++'s <, <=.
  static R cmplt(R a, R b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
  static R cmple(R a, R b) { return _mm256_cmp_ps(a, b, _CMP_LE_OQ); }
  static R cmpgt(R a, R b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
  static R cmpge(R a, R b) { return _mm256_cmp_ps(a, b, _CMP_GE_OQ); }
  static R cmpeq(R a, R b) { return _mm256_cmp_ps(a, b, _CMP_EQ_OQ); }
  static R band(R a, R b) { return _mm256_and_ps(a, b); }
  static R bor(R a, R b) { return _mm256_or_ps(a, b); }
  static R bxor(R a, R b) { return _mm256_xor_ps(a, b); }
  static int movemask(R a) { return _mm256_movemask_ps(a); }
  static R is_pad(const std::uint32_t* prim) {
    __m256i p = _mm256_load_si256(reinterpret_cast<const __m256i*>(prim));
    return _mm256_castsi256_ps(_mm256_cmpeq_epi32(p, _mm256_set1_epi32(-1)));
  }
};

}  // namespace
}  // namespace raio::cpu

#include "cpu_accel_kernels.h"
#include "cpu_accel_packet.h"

namespace raio::cpu {

void intersect_batch_avx2(const AccelW<8>& a, const gpu::SceneView& scene, const gpu::RayItem* rays,
                          gpu::HitItem* hits, std::size_t n) {
  kernels::closest_packets<Avx2V>(a, scene, rays, hits, n);
}

void occluded_batch_avx2(const AccelW<8>& a, const gpu::SceneView& scene, const gpu::ShadowItem* shadows,
                         std::uint8_t* occluded, std::size_t n) {
  kernels::any_packets<Avx2V>(a, scene, shadows, occluded, n);
}

}  // namespace raio::cpu

#pragma GCC pop_options
