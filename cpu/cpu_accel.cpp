// The CpuAccel intersect/occlude stages: dispatch to the AVX-512 kernels (16-ray packets over
// 8-wide nodes, cpu_accel_avx512.cpp), the AVX2 ones (8-ray packets, cpu_accel_avx2.cpp) or the
// SSE2 ones here (4-wide; SSE2 is baseline x86-64), all instances of cpu_accel_kernels.h and
// cpu_packet.h; the shared traversal where there is no CPU layout.
#include <emmintrin.h>

#include "cpu_accel_layout.h"
#include "cpu_intersect.h"
#include "kernels/shared/traverse.h"

namespace raio::cpu {
namespace {

struct SseV {
  using R = __m128;
  static constexpr int W = 4;
  static R load(const float* p) { return _mm_load_ps(p); }
  static void store(float* p, R a) { _mm_store_ps(p, a); }
  static R set1(float x) { return _mm_set1_ps(x); }
  static R zero() { return _mm_setzero_ps(); }
  static R add(R a, R b) { return _mm_add_ps(a, b); }
  static R sub(R a, R b) { return _mm_sub_ps(a, b); }
  static R mul(R a, R b) { return _mm_mul_ps(a, b); }
  static R div(R a, R b) { return _mm_div_ps(a, b); }
  static R min(R a, R b) { return _mm_min_ps(a, b); }
  static R max(R a, R b) { return _mm_max_ps(a, b); }
  static R cmplt(R a, R b) { return _mm_cmplt_ps(a, b); }
  static R cmple(R a, R b) { return _mm_cmple_ps(a, b); }
  static R cmpgt(R a, R b) { return _mm_cmpgt_ps(a, b); }
  static R cmpge(R a, R b) { return _mm_cmpge_ps(a, b); }
  static R cmpeq(R a, R b) { return _mm_cmpeq_ps(a, b); }
  static R band(R a, R b) { return _mm_and_ps(a, b); }
  static R bor(R a, R b) { return _mm_or_ps(a, b); }
  static R bxor(R a, R b) { return _mm_xor_ps(a, b); }
  static int movemask(R a) { return _mm_movemask_ps(a); }
  static R is_pad(const std::uint32_t* prim) {
    __m128i p = _mm_load_si128(reinterpret_cast<const __m128i*>(prim));
    return _mm_castsi128_ps(_mm_cmpeq_epi32(p, _mm_set1_epi32(-1)));
  }
};

}  // namespace
}  // namespace raio::cpu

#include "cpu_accel_kernels.h"

namespace raio::cpu {
namespace {
// The wide kernels lack the paper's MT-epsilon test: such frames take the shared traversal,
// exactly what the GLSL kernels run.
bool shared_only(const CpuAccel& accel, const gpu::FrameParams& fp) {
  return !accel.data || (fp.flags & gpu::RAIO_FLAG_USE_BVH) == 0u || (fp.flags & gpu::RAIO_FLAG_MT_EPSILON) != 0u;
}

// Hits are filtered where the shared traversal filters them: in frames with RAIO_FLAG_HIT_FILTER,
// on the triangles whose flags ask for it.
template <int W>
HitFilter filter_of(const AccelW<W>& a, const gpu::FrameParams& fp) {
  HitFilter f;
  if ((fp.flags & gpu::RAIO_FLAG_HIT_FILTER) != 0u && !a.filters.empty()) f.groups = a.filters.data();
  f.flags = fp.flags;
  return f;
}
}  // namespace

void intersect_batch(const CpuAccel& accel, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  if (shared_only(accel, fp))
    intersect_batch(scene, fp, rays, hits, n);
  else if (accel.data->width == 16)
    intersect_batch_avx512(accel.data->a8, scene, filter_of(accel.data->a8, fp), rays, hits, n);
  else if (accel.data->width == 8)
    intersect_batch_avx2(accel.data->a8, scene, filter_of(accel.data->a8, fp), rays, hits, n);
  else
    kernels::closest_batch<SseV>(accel.data->a4, scene, filter_of(accel.data->a4, fp), rays, hits, n);
}

std::size_t occluded_batch(const CpuAccel& accel, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n) {
  if (shared_only(accel, fp))
    return occluded_batch(scene, fp, shadows, occluded, n);
  const std::size_t stride = fp.light_count;
  if (accel.data->width == 16)
    occluded_batch_avx512(accel.data->a8, scene, filter_of(accel.data->a8, fp), shadows, occluded, n, stride);
  else if (accel.data->width == 8)
    occluded_batch_avx2(accel.data->a8, scene, filter_of(accel.data->a8, fp), shadows, occluded, n, stride);
  else
    kernels::any_batch<SseV>(accel.data->a4, scene, filter_of(accel.data->a4, fp), shadows, occluded, n);
  std::size_t tested = 0;
  for (std::size_t i = 0; i < n; ++i) tested += shadows[i].tmax > 0.0f;
  return tested;
}

}  // namespace raio::cpu
