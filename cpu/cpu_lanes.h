// Lane types for the shading formulas of kernels/shared/shading.h: lane_float, lane_int,
// lane_uint, lane_bool and lane_vec3 over the ray-lane SIMD policy `P` of the including file (an alias for
// Avx512P or Avx2P, cpu_simd_avx512.h, cpu_simd_avx2.h), each operation the one GLM (and the GLSL
// kernels, through bindings.glsl) does on one lane: IEEE add/sub/mul/div/sqrt, glm::min(x, y) =
// y < x ? y : x and glm::max(x, y) = x < y ? y : x (as min_ps(y, x), max_ps(y, x), so NaN and zero
// signs agree), dot as (x + y) + z, GLM's cross, normalize as v * (1 / sqrt(dot(v, v))), reflect
// as I - N * dot(N, I) * 2, truncating int conversion, pow through std::pow and exact_pow through
// the one-item exact_pow lane by lane.
//
// The functions are ordinary (non-template) functions in the types' own namespace: shading.h
// finds them by argument-dependent lookup, a float converts where a lane value is expected (a
// uniform value is the same in every lane), and GLM's scalar functions still serve uniform
// arguments. (Templates over P would not convert floats; hidden friends would escape GCC's
// target pragma and be compiled for the baseline ISA.) Include inside an anonymous namespace
// after a target pragma and `using P = ...;`, once per translation unit.
struct LaneBool {
  P::M m;
};
inline LaneBool operator&&(LaneBool a, LaneBool b) { return {P::mand(a.m, b.m)}; }
inline LaneBool operator||(LaneBool a, LaneBool b) { return {P::mor(a.m, b.m)}; }
inline LaneBool operator!(LaneBool a) { return {P::mandn(P::mask_of(~0u), a.m)}; }
inline bool raio_any(LaneBool a) { return P::bits(a.m) != 0; }

struct LaneFloat {
  P::R v;
  LaneFloat() = default;
  LaneFloat(float x) : v(P::set1(x)) {}
  explicit LaneFloat(P::R x) : v(x) {}
};

struct LaneInt {
  P::I v;
  LaneInt() = default;
  LaneInt(int x) : v(P::iset1(x)) {}
  explicit LaneInt(P::I x) : v(x) {}
  explicit LaneInt(LaneFloat f) : v(P::cvtt(f.v)) {}  // int(x): truncation
};

inline LaneFloat operator+(LaneFloat a, LaneFloat b) { return LaneFloat(P::add(a.v, b.v)); }
inline LaneFloat operator-(LaneFloat a, LaneFloat b) { return LaneFloat(P::sub(a.v, b.v)); }
inline LaneFloat operator*(LaneFloat a, LaneFloat b) { return LaneFloat(P::mul(a.v, b.v)); }
inline LaneFloat operator/(LaneFloat a, LaneFloat b) { return LaneFloat(P::div(a.v, b.v)); }
inline LaneFloat operator-(LaneFloat a) { return LaneFloat(P::neg(a.v)); }
inline LaneFloat& operator*=(LaneFloat& a, LaneFloat b) { return a = a * b; }
inline LaneFloat& operator+=(LaneFloat& a, LaneFloat b) { return a = a + b; }
inline LaneBool operator<(LaneFloat a, LaneFloat b) { return {P::cmplt(a.v, b.v)}; }
inline LaneBool operator<=(LaneFloat a, LaneFloat b) { return {P::cmple(a.v, b.v)}; }
inline LaneBool operator>(LaneFloat a, LaneFloat b) { return {P::cmpgt(a.v, b.v)}; }
inline LaneBool operator>=(LaneFloat a, LaneFloat b) { return {P::cmpge(a.v, b.v)}; }
inline LaneFloat sqrt(LaneFloat a) { return LaneFloat(P::sqrt(a.v)); }
inline LaneFloat inversesqrt(LaneFloat a) { return LaneFloat(1.0f) / sqrt(a); }
inline LaneFloat abs(LaneFloat a) { return LaneFloat(P::abs(a.v)); }
inline LaneFloat min(LaneFloat x, LaneFloat y) { return LaneFloat(P::min(y.v, x.v)); }
inline LaneFloat max(LaneFloat x, LaneFloat y) { return LaneFloat(P::max(y.v, x.v)); }
inline LaneFloat clamp(LaneFloat x, LaneFloat lo, LaneFloat hi) { return min(max(x, lo), hi); }
inline LaneFloat pow(LaneFloat x, LaneFloat y) {
  alignas(64) float a[P::W], b[P::W];
  P::store(a, x.v);
  P::store(b, y.v);
  for (int l = 0; l < P::W; ++l) a[l] = std::pow(a[l], b[l]);
  return LaneFloat(P::load(a));
}
// exact_pow.h's x^y lane by lane (the one-item code itself, so the bits are its bits), for the
// lanes with x > 0 (exact_pow's domain; the others give 0 and are selected away by the caller).
inline LaneFloat exact_pow(LaneFloat x, LaneFloat y) {
  alignas(64) float a[P::W], b[P::W];
  P::store(a, x.v);
  P::store(b, y.v);
  for (int l = 0; l < P::W; ++l) a[l] = a[l] > 0.0f ? gpu::exact_pow(a[l], b[l]) : 0.0f;
  return LaneFloat(P::load(a));
}
inline LaneBool operator==(LaneFloat a, LaneFloat b) { return {P::cmpeq(a.v, b.v)}; }
inline LaneFloat raio_select(LaneBool c, LaneFloat a, LaneFloat b) { return LaneFloat(P::blend(c.m, b.v, a.v)); }

inline LaneInt operator-(LaneInt a) { return LaneInt(P::isub(P::iset1(0), a.v)); }
inline LaneInt operator+(LaneInt a, LaneInt b) { return LaneInt(P::iadd(a.v, b.v)); }
inline LaneInt raio_select(LaneBool c, LaneInt a, LaneInt b) { return LaneInt(P::iblend(c.m, b.v, a.v)); }
inline LaneInt floatBitsToInt(LaneFloat a) { return LaneInt(P::castfi(a.v)); }
inline LaneFloat intBitsToFloat(LaneInt a) { return LaneFloat(P::castif(a.v)); }

// uint lanes: the same 32-bit registers as LaneInt; an add wraps, as uint's does in C++ and GLSL.
struct LaneUint {
  P::I v;
  LaneUint() = default;
  explicit LaneUint(P::I x) : v(x) {}
  explicit LaneUint(LaneInt a) : v(a.v) {}  // uint(int): the same bits
};
inline LaneUint operator+(LaneUint a, LaneUint b) { return LaneUint(P::iadd(a.v, b.v)); }
inline LaneUint floatBitsToUint(LaneFloat a) { return LaneUint(P::castfi(a.v)); }
inline LaneFloat uintBitsToFloat(LaneUint a) { return LaneFloat(P::castif(a.v)); }

struct LaneVec3 {
  LaneFloat x, y, z;
  LaneVec3() = default;
  explicit LaneVec3(LaneFloat a) : x(a), y(a), z(a) {}
  LaneVec3(LaneFloat a, LaneFloat b, LaneFloat c) : x(a), y(b), z(c) {}
  LaneVec3(const glm::vec3& g) : x(g.x), y(g.y), z(g.z) {}
};

inline LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline LaneVec3 operator*(const LaneVec3& a, const LaneVec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline LaneVec3 operator*(const LaneVec3& a, LaneFloat s) { return {a.x * s, a.y * s, a.z * s}; }
inline LaneVec3 operator/(const LaneVec3& a, LaneFloat s) { return {a.x / s, a.y / s, a.z / s}; }
inline LaneVec3 operator-(const LaneVec3& a) { return {-a.x, -a.y, -a.z}; }
inline LaneFloat dot(const LaneVec3& a, const LaneVec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline LaneVec3 cross(const LaneVec3& a, const LaneVec3& b) {
  return {a.y * b.z - b.y * a.z, a.z * b.x - b.z * a.x, a.x * b.y - b.x * a.y};
}
inline LaneVec3 normalize(const LaneVec3& v) { return v * inversesqrt(dot(v, v)); }
inline LaneVec3 reflect(const LaneVec3& i, const LaneVec3& n) { return i - n * dot(n, i) * LaneFloat(2.0f); }
inline LaneVec3 raio_select(LaneBool c, const LaneVec3& a, const LaneVec3& b) {
  return {raio_select(c, a.x, b.x), raio_select(c, a.y, b.y), raio_select(c, a.z, b.z)};
}
