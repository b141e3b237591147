// Lane types for the shading formulas of kernels/shared/shading.h: lane_float, lane_int,
// lane_bool and lane_vec3 over a ray-lane SIMD policy P (cpu_simd_avx512.h, cpu_simd_avx2.h),
// each operation the one GLM (and the GLSL kernels, through bindings.glsl) does on one lane:
// IEEE add/sub/mul/div/sqrt, glm::min(x, y) = y < x ? y : x and glm::max(x, y) = x < y ? y : x
// (as min_ps(y, x), max_ps(y, x), so NaN and zero signs agree), dot as (x + y) + z, GLM's cross,
// normalize as v * (1 / sqrt(dot(v, v))), reflect as I - N * dot(N, I) * 2, truncating int
// conversion, pow through std::pow lane by lane. Operators and functions are hidden friends:
// found by argument-dependent lookup only, so they accept floats where a lane value is
// expected (a uniform value is the same in every lane) and never hide GLM's scalar functions
// for uniform arguments. Include inside an anonymous namespace after a target pragma, like the
// policies.
template <class P>
struct LaneBool {
  typename P::M m;
  friend LaneBool operator&&(LaneBool a, LaneBool b) { return {P::mand(a.m, b.m)}; }
  friend LaneBool operator||(LaneBool a, LaneBool b) { return {P::mor(a.m, b.m)}; }
  friend LaneBool operator!(LaneBool a) { return {P::mandn(P::mask_of(~0u), a.m)}; }
  friend bool raio_any(LaneBool a) { return P::bits(a.m) != 0; }
};

template <class P>
struct LaneFloat;

template <class P>
struct LaneInt {
  typename P::I v;
  LaneInt() = default;
  LaneInt(int x) : v(P::iset1(x)) {}
  explicit LaneInt(typename P::I x) : v(x) {}
  explicit LaneInt(LaneFloat<P> f) : v(P::cvtt(f.v)) {}  // int(x): truncation
  friend LaneInt operator-(LaneInt a) { return LaneInt(P::isub(P::iset1(0), a.v)); }
  friend LaneInt operator+(LaneInt a, LaneInt b) { return LaneInt(P::iadd(a.v, b.v)); }
  friend LaneInt raio_select(LaneBool<P> c, LaneInt a, LaneInt b) { return LaneInt(P::iblend(c.m, b.v, a.v)); }
  friend LaneFloat<P> intBitsToFloat(LaneInt a) { return LaneFloat<P>(P::castif(a.v)); }
};

template <class P>
struct LaneFloat {
  using R = typename P::R;
  R v;
  LaneFloat() = default;
  LaneFloat(float x) : v(P::set1(x)) {}
  explicit LaneFloat(R x) : v(x) {}
  friend LaneFloat operator+(LaneFloat a, LaneFloat b) { return LaneFloat(P::add(a.v, b.v)); }
  friend LaneFloat operator-(LaneFloat a, LaneFloat b) { return LaneFloat(P::sub(a.v, b.v)); }
  friend LaneFloat operator*(LaneFloat a, LaneFloat b) { return LaneFloat(P::mul(a.v, b.v)); }
  friend LaneFloat operator/(LaneFloat a, LaneFloat b) { return LaneFloat(P::div(a.v, b.v)); }
  friend LaneFloat operator-(LaneFloat a) { return LaneFloat(P::neg(a.v)); }
  LaneFloat& operator*=(LaneFloat b) { return *this = *this * b; }
  LaneFloat& operator+=(LaneFloat b) { return *this = *this + b; }
  friend LaneBool<P> operator<(LaneFloat a, LaneFloat b) { return {P::cmplt(a.v, b.v)}; }
  friend LaneBool<P> operator<=(LaneFloat a, LaneFloat b) { return {P::cmple(a.v, b.v)}; }
  friend LaneBool<P> operator>(LaneFloat a, LaneFloat b) { return {P::cmpgt(a.v, b.v)}; }
  friend LaneBool<P> operator>=(LaneFloat a, LaneFloat b) { return {P::cmpge(a.v, b.v)}; }
  friend LaneFloat sqrt(LaneFloat a) { return LaneFloat(P::sqrt(a.v)); }
  friend LaneFloat inversesqrt(LaneFloat a) { return LaneFloat(1.0f) / sqrt(a); }
  friend LaneFloat abs(LaneFloat a) { return LaneFloat(P::abs(a.v)); }
  friend LaneFloat min(LaneFloat x, LaneFloat y) { return LaneFloat(P::min(y.v, x.v)); }
  friend LaneFloat max(LaneFloat x, LaneFloat y) { return LaneFloat(P::max(y.v, x.v)); }
  friend LaneFloat clamp(LaneFloat x, LaneFloat lo, LaneFloat hi) { return min(max(x, lo), hi); }
  friend LaneFloat pow(LaneFloat x, LaneFloat y) {
    alignas(64) float a[P::W], b[P::W];
    P::store(a, x.v);
    P::store(b, y.v);
    for (int l = 0; l < P::W; ++l) a[l] = std::pow(a[l], b[l]);
    return LaneFloat(P::load(a));
  }
  friend LaneInt<P> floatBitsToInt(LaneFloat a) { return LaneInt<P>(P::castfi(a.v)); }
  friend LaneFloat raio_select(LaneBool<P> c, LaneFloat a, LaneFloat b) { return LaneFloat(P::blend(c.m, b.v, a.v)); }
};

template <class P>
struct LaneVec3 {
  using F = LaneFloat<P>;
  F x, y, z;
  LaneVec3() = default;
  explicit LaneVec3(F a) : x(a), y(a), z(a) {}
  LaneVec3(F a, F b, F c) : x(a), y(b), z(c) {}
  LaneVec3(const glm::vec3& g) : x(g.x), y(g.y), z(g.z) {}
  friend LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend LaneVec3 operator*(const LaneVec3& a, const LaneVec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
  friend LaneVec3 operator*(const LaneVec3& a, F s) { return {a.x * s, a.y * s, a.z * s}; }
  friend LaneVec3 operator/(const LaneVec3& a, F s) { return {a.x / s, a.y / s, a.z / s}; }
  friend LaneVec3 operator-(const LaneVec3& a) { return {-a.x, -a.y, -a.z}; }
  friend F dot(const LaneVec3& a, const LaneVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  friend LaneVec3 cross(const LaneVec3& a, const LaneVec3& b) {
    return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
  }
  friend LaneVec3 normalize(const LaneVec3& v) { return v * inversesqrt(dot(v, v)); }
  friend LaneVec3 reflect(const LaneVec3& i, const LaneVec3& n) { return i - n * dot(n, i) * F(2.0f); }
  friend LaneVec3 raio_select(LaneBool<P> c, const LaneVec3& a, const LaneVec3& b) {
    return {raio_select(c, a.x, b.x), raio_select(c, a.y, b.y), raio_select(c, a.z, b.z)};
  }
};
