// offset_ray_origin (kernels/shared/shading.h, its constants in ray_offset.h), the secondary-ray
// origin both backends use: the two regimes of Wachter & Binder's method checked against their
// definitions in double and in bit arithmetic, and the inputs where the bit step overflows or the
// normal is not finite (the sanitizer job runs this program: a signed overflow there is a test
// failure).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "shared/shading.h"  // offset_ray_origin over lane types (one lane here)

using namespace raio::gpu;

namespace {
std::int64_t ordered_bits(float f) {
  // Monotone in f: the float's sign-magnitude bits as a signed integer line.
  const std::int32_t b = std::bit_cast<std::int32_t>(f);
  return b < 0 ? -std::int64_t(b & 0x7fffffff) : std::int64_t(b);
}
}  // namespace

TEST(RayOffset, NearTheOriginTheStepIsAFixedFractionOfTheNormal) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> near(-RAIO_OFFSET_ORIGIN * 0.999f, RAIO_OFFSET_ORIGIN * 0.999f), unit(-1.0f, 1.0f);
  for (int i = 0; i < 100000; ++i) {
    const float p = near(rng), n = unit(rng);
    EXPECT_EQ(offset_component(p, n), p + RAIO_OFFSET_FLOAT_SCALE * n) << p << " " << n;
  }
}

TEST(RayOffset, NegativeDenormalsAndZerosStepByTheFloatRule) {
  // The bits of these (0x80000000..0x800000ff) plus a negative ulp step overflowed int32.
  for (std::uint32_t bits : {0x80000000u, 0x80000001u, 0x80000011u, 0x800000ffu, 0x00000000u, 0x00000011u}) {
    const float p = std::bit_cast<float>(bits);
    for (float n : {1.0f, -1.0f, 0.5f, -0.75f}) {
      const float got = offset_component(p, n);
      EXPECT_EQ(got, p + RAIO_OFFSET_FLOAT_SCALE * n) << std::hex << bits << " " << n;
      EXPECT_EQ(std::signbit(got), n < 0.0f) << std::hex << bits << " " << n;  // it moved along n
    }
  }
}

TEST(RayOffset, AwayFromTheOriginTheStepIsAnUlpCountAlongTheNormal) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> mag(0.0f, 30.0f), unit(-1.0f, 1.0f);
  for (int i = 0; i < 100000; ++i) {
    const float sign = (i & 1) ? -1.0f : 1.0f;
    const float p = sign * std::exp2(mag(rng) - 5.0f) * 1.0001f;  // |p| from 1/32 up to 2^25
    if (std::abs(p) < RAIO_OFFSET_ORIGIN) continue;
    const float n = unit(rng);
    const std::int64_t ulps = std::int64_t(RAIO_OFFSET_INT_SCALE * n);  // truncation, as the kernel does
    // Along n by |ulps| ulps: the signed step in the ordered integer line is +ulps whatever p's sign.
    EXPECT_EQ(ordered_bits(offset_component(p, n)) - ordered_bits(p), ulps) << p << " " << n;
  }
}

TEST(RayOffset, ANormalThatIsNotFiniteLeavesAFarPointWhereItIs) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (float p : {1.0f, -3.5f, 1e30f, -1e30f})
    for (float n : {nan, inf, -inf}) EXPECT_EQ(offset_component(p, n), p) << p << " " << n;
}

TEST(RayOffset, TheVectorFormOffsetsEachComponentOnItsOwn) {
  const vec3 p(-1e-40f, 5.0f, -7e5f), n(0.0f, 0.6f, -0.8f);
  const vec3 o = offset_ray_origin(p, n);
  EXPECT_EQ(o.x, offset_component(p.x, n.x));
  EXPECT_EQ(o.y, offset_component(p.y, n.y));
  EXPECT_EQ(o.z, offset_component(p.z, n.z));
  EXPECT_GT(o.y, p.y);
  EXPECT_LT(o.z, p.z);
}
