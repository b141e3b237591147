// exact_pow (kernels/shared/exact_pow.h), the shading pow() both backends compute to the same
// bits: against std::pow in double over the range shading uses (cosines in (0, 1], shininess
// 1..10000), and the exact cases.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shared/exact_pow.h"
#include "shared/exact_trig.h"

using namespace raio::gpu;

TEST(ExactPow, MatchesTheLibraryToAFewUlps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> cosine(1e-4f, 1.0f), shininess(1.0f, 10000.0f), small(1.0f, 64.0f);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const float x = cosine(rng);
    const float y = (i & 1) ? shininess(rng) : small(rng);
    const double want = std::pow(double(x), double(y));
    if (want < 1e-30) continue;  // far below anything a pixel shows (and below 2^-100)
    const double got = exact_pow(x, y);
    const double rel = std::abs(got - want) / want;
    // The exponent v = y log2(x) carries log2's few ulps times y and one rounding of v, so the
    // error grows with |v| (x^y = 2^v): a few ulps per unit of |v|. Where |v| is large the
    // lobe is far below what a pixel shows (2^-24 at |v| = 24).
    const double v = std::abs(double(y) * std::log2(double(x)));
    worst = std::max(worst, rel / (1.0 + v));
    ASSERT_LT(rel, 2e-7 * (1.0 + v)) << x << "^" << y;
  }
  std::printf("worst relative error per unit of |y log2 x|: %.3g\n", worst);
  // Near 1, where high shininess lives, log2 must stay accurate in relative terms.
  for (float x : {0.999f, 0.9999f, 0.99999f})
    EXPECT_NEAR(exact_pow(x, 10000.0f) / std::pow(double(x), 10000.0), 1.0, 1e-5) << x;
  EXPECT_EQ(exact_pow(1.0f, 12345.0f), 1.0f);
  EXPECT_EQ(exact_pow(0.5f, 3.0f), 0.125f);
  EXPECT_EQ(exact_pow(0.25f, 0.5f), 0.5f);
  EXPECT_EQ(exact_pow(1e-20f, 100.0f), 0.0f);
}

// exact_atan2 / exact_acos (kernels/shared/exact_trig.h), the environment lookup's angles:
// against the library in double over every quadrant, the axes and the poles.
TEST(ExactTrig, MatchesTheLibraryToAFewTenMillionthsOfARadian) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> coord(-1.0f, 1.0f);
  double worst_atan = 0.0, worst_acos = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float y = coord(rng), x = coord(rng);
    const double a = std::abs(double(exact_atan2(y, x)) - std::atan2(double(y), double(x)));
    worst_atan = std::max(worst_atan, a);
    ASSERT_LT(a, 1e-6) << "atan2(" << y << ", " << x << ")";
    const double c = std::abs(double(exact_acos(x)) - std::acos(double(x)));
    worst_acos = std::max(worst_acos, c);
    ASSERT_LT(c, 2e-6) << "acos(" << x << ")";  // near +-1, acos' slope makes x's rounding show
  }
  std::printf("worst error: atan2 %.3g rad, acos %.3g rad\n", worst_atan, worst_acos);
  constexpr double kPi = 3.14159265358979;
  EXPECT_EQ(exact_atan2(0.0f, 0.0f), 0.0f);
  EXPECT_NEAR(exact_atan2(0.0f, -1.0f), kPi, 1e-6);
  EXPECT_NEAR(exact_atan2(1.0f, 0.0f), kPi / 2, 1e-6);
  EXPECT_NEAR(exact_atan2(-1.0f, 0.0f), -kPi / 2, 1e-6);
  EXPECT_NEAR(exact_atan2(1.0f, 1.0f), kPi / 4, 1e-6);
  EXPECT_NEAR(exact_acos(1.0f), 0.0, 1e-7);
  EXPECT_NEAR(exact_acos(-1.0f), kPi, 1e-6);
  EXPECT_NEAR(exact_acos(0.0f), kPi / 2, 1e-6);
}
