// The ray-lane policy of 16-ray packets over AVX-512 registers (cpu_packet.h): compares return
// __mmask16 mask registers, blends are masked moves. Include only after a target pragma that
// enables AVX-512 F (cpu_accel_avx512.cpp), inside an anonymous namespace (see cpu_simd_avx2.h).
// min/max keep SSE's operand semantics (the second operand on ties and NaN), compares are
// ordered and quiet (false on NaN): the lane-for-lane rules the scalar code's operators follow.
struct Avx512P {
  using R = __m512;
  using M = __mmask16;
  using I = __m512i;
  static constexpr int W = 16;
  static R load(const float* p) { return _mm512_load_ps(p); }
  static void store(float* p, R a) { _mm512_store_ps(p, a); }
  static R set1(float x) { return _mm512_set1_ps(x); }
  static R zero() { return _mm512_setzero_ps(); }
  static R add(R a, R b) { return _mm512_add_ps(a, b); }
  static R sub(R a, R b) { return _mm512_sub_ps(a, b); }
  static R mul(R a, R b) { return _mm512_mul_ps(a, b); }
  static R div(R a, R b) { return _mm512_div_ps(a, b); }
  static R min(R a, R b) { return _mm512_min_ps(a, b); }
  static R max(R a, R b) { return _mm512_max_ps(a, b); }
  static M cmplt(R a, R b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
  static M cmple(R a, R b) { return _mm512_cmp_ps_mask(a, b, _CMP_LE_OQ); }
  static M cmpgt(R a, R b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
  static M cmpge(R a, R b) { return _mm512_cmp_ps_mask(a, b, _CMP_GE_OQ); }
  static M cmpeq(R a, R b) { return _mm512_cmp_ps_mask(a, b, _CMP_EQ_OQ); }
  static unsigned bits(M m) { return unsigned(m); }
  static M mask_of(unsigned b) { return M(b); }
  static M mand(M a, M b) { return M(a & b); }
  static M mor(M a, M b) { return M(a | b); }
  static M mandn(M a, M b) { return M(a & ~b); }
  static R blend(M m, R a, R b) { return _mm512_mask_blend_ps(m, a, b); }  // m ? b : a
  static R neg(R a) { return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(a), _mm512_set1_epi32(int(0x80000000u)))); }
  static R abs(R a) { return _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(a), _mm512_set1_epi32(0x7fffffff))); }
  // base[idx[l]] per lane (idx: W ints, 64-byte aligned).
  static R gather(const float* base, const std::int32_t* idx) {
    return _mm512_i32gather_ps(_mm512_load_si512(idx), base, 4);
  }
  static float hmin(R a) { return _mm512_reduce_min_ps(a); }
  static float hmax(R a) { return _mm512_reduce_max_ps(a); }
  static M finite(R a) { return _mm512_cmp_ps_mask(abs(a), _mm512_set1_ps(3.40282347e38f), _CMP_LE_OQ); }
  static R sqrt(R a) { return _mm512_sqrt_ps(a); }
  // Integer lanes (cpu_lanes.h).
  static I iset1(int x) { return _mm512_set1_epi32(x); }
  static I iadd(I a, I b) { return _mm512_add_epi32(a, b); }
  static I isub(I a, I b) { return _mm512_sub_epi32(a, b); }
  static I iblend(M m, I a, I b) { return _mm512_mask_blend_epi32(m, a, b); }  // m ? b : a
  static I cvtt(R a) { return _mm512_cvttps_epi32(a); }  // 0x80000000 out of range, as cvttss2si
  static I castfi(R a) { return _mm512_castps_si512(a); }
  static R castif(I a) { return _mm512_castsi512_ps(a); }
  // base[idx[l]] as 32-bit words, for lanes in m (others 0).
  static I igather(M m, const void* base, I idx) { return _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), m, idx, base, 4); }
  static R fgather(M m, const float* base, I idx) { return _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m, idx, base, 4); }
  static I iload(const void* p) { return _mm512_loadu_si512(p); }
  static void istore(void* p, I a) { _mm512_storeu_si512(p, a); }
  static I imul(I a, int k) { return _mm512_mullo_epi32(a, _mm512_set1_epi32(k)); }
  static M icmpeq(I a, I b) { return _mm512_cmpeq_epi32_mask(a, b); }
};
