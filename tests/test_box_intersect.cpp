// intersect_box_signs (the GPU traversal's box test, shared/box_intersect.h) must answer what
// intersect_box answers: the same hit or miss and the same entry distance (a zero's sign
// aside), since the traversal's hits are only the shared traversal's if every box decision is.
// Checked on the cases its shortcuts are about (origin on a box plane, the -0.0 exit, rays
// parallel to an axis, boxes behind or flat) and on many random rays and boxes whose
// coordinates sit on a coarse grid, so origins on planes and equal distances are common.
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "kernels/shared/traverse.h"

namespace raio {
namespace {

using gpu::vec3;

float signs_test(vec3 o, vec3 d, vec3 lo, vec3 hi, float tmax) {
  vec3 inv = gpu::safe_inverse(d);
  return gpu::intersect_box_signs(o, inv, glm::lessThan(inv, vec3(0.0f)), lo, hi, tmax);
}

float reference(vec3 o, vec3 d, vec3 lo, vec3 hi, float tmax) {
  return gpu::intersect_box(o, gpu::safe_inverse(d), lo, hi, tmax);
}

void expect_same(vec3 o, vec3 d, vec3 lo, vec3 hi, float tmax) {
  float a = signs_test(o, d, lo, hi, tmax);
  float b = reference(o, d, lo, hi, tmax);
  ASSERT_EQ(a >= 0.0f, b >= 0.0f) << "hit/miss differ: o " << o.x << ' ' << o.y << ' ' << o.z << " d " << d.x
                                  << ' ' << d.y << ' ' << d.z << " tmax " << tmax;
  if (b >= 0.0f) {
    ASSERT_EQ(a, b);
  }
}

// A shadow ray leaving a surface that is the box's far x plane gives an x exit of -0.0; y
// says the box is behind. intersect_box: miss. Taking the integer minimum of the raw bits
// would pick -0.0 (the smallest integer) over y's negative exit and report a hit.
TEST(BoxSigns, NegativeZeroExitDoesNotHideABoxBehind) {
  vec3 lo(0.0f), hi(1.0f);
  vec3 o(0.0f, 2.0f, 0.5f);  // on the x = 0 plane, above the box
  vec3 d(-1.0f, 1.0f, 0.25f);
  EXPECT_LT(reference(o, d, lo, hi, 10.0f), 0.0f);
  EXPECT_LT(signs_test(o, d, lo, hi, 10.0f), 0.0f);
  // The same origin with the ray going down into the box's plane region: both hit at 0.
  vec3 down(-1.0f, -1.0f, 0.25f);
  EXPECT_EQ(signs_test(vec3(0.0f, 0.5f, 0.5f), down, lo, hi, 10.0f), 0.0f);
  EXPECT_EQ(reference(vec3(0.0f, 0.5f, 0.5f), down, lo, hi, 10.0f), 0.0f);
}

TEST(BoxSigns, AxisParallelRaysFlatBoxesAndTheBound) {
  vec3 lo(-1.0f, -1.0f, 2.0f), hi(1.0f, 1.0f, 2.0f);  // flat in z
  for (float x : {-1.0f, -0.5f, 0.0f, 1.0f, 1.5f})
    for (float tmax : {1.0f, 2.0f, 3.0f}) {
      expect_same(vec3(x, 0.0f, 0.0f), vec3(0.0f, 0.0f, 1.0f), lo, hi, tmax);
      expect_same(vec3(x, 0.0f, 4.0f), vec3(0.0f, 0.0f, -1.0f), lo, hi, tmax);
      expect_same(vec3(x, 1.0f, 0.0f), vec3(0.0f, -0.0f, 1.0f), lo, hi, tmax);
    }
  // Origin inside: entry 0; origin exactly on every plane of a point box.
  expect_same(vec3(0.0f, 0.0f, 2.0f), vec3(0.3f, -0.2f, 1.0f), lo, hi, 5.0f);
  expect_same(vec3(1.0f), vec3(-1.0f, -1.0f, -1.0f), vec3(1.0f), vec3(1.0f), 1.0f);
  expect_same(vec3(1.0f), vec3(1.0f, 1.0f, 1.0f), vec3(1.0f), vec3(1.0f), 1.0f);
}

TEST(BoxSigns, RandomRaysAndBoxesOnAGrid) {
  std::mt19937 rng(20261214);
  std::uniform_int_distribution<int> cell(-4, 4);
  std::uniform_int_distribution<int> axis_dir(-2, 2);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  long hits = 0, n = 0;
  for (int i = 0; i < 2000000; ++i) {
    auto grid = [&] { return vec3(float(cell(rng)), float(cell(rng)), float(cell(rng))) * 0.25f; };
    vec3 a = grid(), b = grid();
    vec3 lo = glm::min(a, b), hi = glm::max(a, b);
    vec3 o = (i % 3 == 0) ? grid() : vec3(u(rng), u(rng), u(rng)) * 1.5f;
    vec3 d;
    if (i % 4 == 0)  // directions with zero and signed-zero components
      d = vec3(float(axis_dir(rng)), float(axis_dir(rng)), (i % 8 == 0) ? -0.0f : float(axis_dir(rng)));
    else
      d = vec3(u(rng), u(rng), u(rng));
    if (d == vec3(0.0f)) d = vec3(0.0f, 0.0f, 1.0f);
    float tmax = (i % 5 == 0) ? 1e30f : std::abs(u(rng)) * 4.0f + 1e-6f;
    expect_same(o, d, lo, hi, tmax);
    if (HasFatalFailure()) return;
    hits += reference(o, d, lo, hi, tmax) >= 0.0f;
    ++n;
  }
  std::printf("%ld random cases, %ld hits, all decisions and entry distances equal\n", n, hits);
  EXPECT_GT(hits, n / 20);  // the set exercises hits as well as misses
  EXPECT_LT(hits, n - n / 20);
}

}  // namespace
}  // namespace raio
