// SIMD policies over AVX2 registers (8 floats) for cpu_accel_kernels.h and cpu_packet.h. Include
// only after a target pragma that enables AVX2 (cpu_accel_avx2.cpp, cpu_accel_avx512.cpp), and
// inside an anonymous namespace: each translation unit then owns a copy compiled for its own
// target, and no instantiation can be merged into code that runs on a CPU without it.
//
// Avx2V: the node/triangle-group policy (compares return vector masks, movemask reads them).
// Avx2P: the ray-lane policy of packets (8 rays; compares return a mask type M).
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

struct Avx2P : Avx2V {
  using M = __m256;
  using I = __m256i;
  static unsigned bits(M m) { return unsigned(_mm256_movemask_ps(m)); }
  static M mask_of(unsigned b) {
    const __m256i lane = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    __m256i v = _mm256_and_si256(_mm256_set1_epi32(int(b)), lane);
    return _mm256_castsi256_ps(_mm256_cmpeq_epi32(v, lane));
  }
  static M mand(M a, M b) { return _mm256_and_ps(a, b); }
  static M mor(M a, M b) { return _mm256_or_ps(a, b); }
  static M mandn(M a, M b) { return _mm256_andnot_ps(b, a); }  // a & ~b
  static R blend(M m, R a, R b) { return _mm256_blendv_ps(a, b, m); }  // m ? b : a
  static R neg(R a) { return _mm256_xor_ps(a, _mm256_set1_ps(-0.0f)); }
  static R abs(R a) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), a); }
  // base[idx[l]] per lane (idx: W ints, 32-byte aligned).
  static R gather(const float* base, const std::int32_t* idx) {
    return _mm256_i32gather_ps(base, _mm256_load_si256(reinterpret_cast<const __m256i*>(idx)), 4);
  }
  static float hmin(R a) {
    __m128 m = _mm_min_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
    m = _mm_min_ps(m, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_min_ss(m, _mm_movehdup_ps(m)));
  }
  static float hmax(R a) {
    __m128 m = _mm_max_ps(_mm256_castps256_ps128(a), _mm256_extractf128_ps(a, 1));
    m = _mm_max_ps(m, _mm_movehl_ps(m, m));
    return _mm_cvtss_f32(_mm_max_ss(m, _mm_movehdup_ps(m)));
  }
  static M finite(R a) { return _mm256_cmp_ps(abs(a), _mm256_set1_ps(3.40282347e38f), _CMP_LE_OQ); }
  static R sqrt(R a) { return _mm256_sqrt_ps(a); }
  // Integer lanes (cpu_lanes.h).
  static I iset1(int x) { return _mm256_set1_epi32(x); }
  static I iadd(I a, I b) { return _mm256_add_epi32(a, b); }
  static I isub(I a, I b) { return _mm256_sub_epi32(a, b); }
  static I iblend(M m, I a, I b) {  // m ? b : a
    return _mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(a), _mm256_castsi256_ps(b), m));
  }
  static I cvtt(R a) { return _mm256_cvttps_epi32(a); }  // 0x80000000 out of range, as cvttss2si
  static I castfi(R a) { return _mm256_castps_si256(a); }
  static R castif(I a) { return _mm256_castsi256_ps(a); }
  static I igather(M m, const void* base, I idx) {
    return _mm256_mask_i32gather_epi32(_mm256_setzero_si256(), static_cast<const int*>(base), idx,
                                       _mm256_castps_si256(m), 4);
  }
  static R fgather(M m, const float* base, I idx) { return _mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, idx, m, 4); }
  static I iload(const void* p) { return _mm256_loadu_si256(static_cast<const __m256i*>(p)); }
  static void istore(void* p, I a) { _mm256_storeu_si256(static_cast<__m256i*>(p), a); }
  static I imul(I a, int k) { return _mm256_mullo_epi32(a, _mm256_set1_epi32(k)); }
  static M icmpeq(I a, I b) { return _mm256_castsi256_ps(_mm256_cmpeq_epi32(a, b)); }
};
