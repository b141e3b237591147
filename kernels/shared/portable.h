// One dialect for C++20 (with GLM) and GLSL 4.60. Every file in kernels/shared/ includes this
// first, so a struct or formula is written once and compiled by both backends.
#ifndef RAIO_PORTABLE_H
#define RAIO_PORTABLE_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>

namespace raio::gpu {
using glm::bvec3;
using glm::ivec2;
using glm::ivec3;
using glm::ivec4;
using glm::mat3;
using glm::mat4;
using glm::uvec2;
using glm::uvec3;
using glm::uvec4;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using uint = std::uint32_t;
using namespace glm;
}  // namespace raio::gpu

// GLSL qualifiers expressed as C++ types. `precise` has no C++ spelling: the CPU side is
// compiled with -ffp-contract=off, which gives the same guarantee for the whole file.
#define RAIO_INOUT(T) T&
#define RAIO_OUT(T) T&
#define RAIO_IN(T) const T&
#define RAIO_FN inline
#define RAIO_PRECISE
#define RAIO_CONST static constexpr
#define RAIO_NAMESPACE_BEGIN namespace raio::gpu {
#define RAIO_NAMESPACE_END }
#define RAIO_STATIC_ASSERT(c, m) static_assert(c, m)

// The lane types of shading.h's formulas: one lane here. cpu/cpu_shade_avx512.cpp declares
// 16-lane types of these names in its own namespace and includes shading.h again there.
namespace raio::gpu {
using lane_float = float;
using lane_int = int;
using lane_uint = std::uint32_t;
using lane_bool = bool;
using lane_vec3 = glm::vec3;
template <class T>
inline T raio_select(bool c, T a, T b) { return c ? a : b; }
inline bool raio_any(bool c) { return c; }
}  // namespace raio::gpu
#define RAIO_SELECT(c, a, b) raio_select((c), (a), (b))
#define RAIO_ANY(c) raio_any(c)

#else  // GLSL

#extension GL_EXT_scalar_block_layout : require
#extension GL_GOOGLE_include_directive : require

#define RAIO_INOUT(T) inout T
#define RAIO_OUT(T) out T
#define RAIO_IN(T) T
#define RAIO_FN
#define RAIO_PRECISE precise
#define RAIO_CONST const
#define RAIO_NAMESPACE_BEGIN
#define RAIO_NAMESPACE_END
#define RAIO_STATIC_ASSERT(c, m)
#define lane_float float
#define lane_int int
#define lane_uint uint
#define lane_bool bool
#define lane_vec3 vec3
#define RAIO_SELECT(c, a, b) ((c) ? (a) : (b))
#define RAIO_ANY(c) (c)

#endif

#endif
