// The scheduler's rectangle queue: every piece cut off a region is a rectangle inside it, no
// larger than asked, and the pieces cover the region exactly once, whatever the sizes asked
// for and from whichever end they are taken.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "engine/tile_queue.h"

using namespace raio;

namespace {

// Takes pieces until the pool is empty and counts how often each pixel was covered.
std::vector<int> cover(const PixelRect& region, std::uint64_t seed, std::size_t cap) {
  TilePool pool;
  pool.push_back(region);
  std::vector<int> count(region.pixels(), 0);
  std::mt19937_64 rng(seed);
  while (!pool.empty()) {
    const std::size_t before = pool.pixels();
    const std::size_t target = 1 + rng() % cap;
    const PixelRect t = (rng() & 1) ? pool.take_back(target, cap) : pool.take_front(target, cap);
    EXPECT_FALSE(t.empty());
    EXPECT_TRUE(region.contains(t)) << t.text();
    EXPECT_LE(t.pixels(), cap) << t.text();
    EXPECT_EQ(pool.pixels(), before - t.pixels());
    for (std::uint32_t y = t.y; y < t.y + t.h; ++y)
      for (std::uint32_t x = t.x; x < t.x + t.w; ++x) ++count[std::size_t(y - region.y) * region.w + (x - region.x)];
  }
  return count;
}

}  // namespace

TEST(TileQueue, PiecesCoverTheRegionOnce) {
  const PixelRect regions[] = {{0, 0, 64, 48}, {13, 7, 97, 31}, {0, 0, 1, 200}, {5, 5, 300, 1}, {0, 0, 130, 66}};
  for (const PixelRect& r : regions)
    for (std::size_t cap : {std::size_t(1), std::size_t(7), std::size_t(500), std::size_t(100000)})
      for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        const std::vector<int> c = cover(r, seed, cap);
        for (std::size_t i = 0; i < c.size(); ++i) ASSERT_EQ(c[i], 1) << r.text() << " cap " << cap << " pixel " << i;
      }
}

TEST(TileQueue, RowsFirstInEvenCountsThenColumns) {
  // Whole rows when two fit, in even counts (the Vulkan raygen's 4x2 blocks want row pairs).
  Cut c = cut_front({0, 0, 100, 50}, 1000, 1u << 20);
  EXPECT_EQ(c.piece, (PixelRect{0, 0, 100, 10}));
  EXPECT_EQ(c.rest[1], (PixelRect{0, 10, 100, 40}));
  EXPECT_TRUE(c.rest[0].empty());
  c = cut_front({0, 0, 100, 50}, 1150, 1u << 20);
  EXPECT_EQ(c.piece.h, 10u);  // 11 rows fit, rounded down to even
  // A row wider than the piece: the first columns (a multiple of 4) of the first two rows.
  EXPECT_EQ(cut_front({8, 4, 100, 50}, 120, 1u << 20).piece, (PixelRect{8, 4, 100, 1}));  // one row fits
  c = cut_front({8, 4, 100, 50}, 60, 1u << 20);
  EXPECT_EQ(c.piece, (PixelRect{8, 4, 28, 2}));
  EXPECT_EQ(c.rest[0], (PixelRect{36, 4, 72, 2}));
  EXPECT_EQ(c.rest[1], (PixelRect{8, 6, 100, 48}));
  // From the far end: the last rows, or the last columns of the last two rows.
  c = cut_back({0, 0, 100, 50}, 1000, 1u << 20);
  EXPECT_EQ(c.piece, (PixelRect{0, 40, 100, 10}));
  c = cut_back({0, 0, 100, 50}, 60, 1u << 20);
  EXPECT_EQ(c.piece, (PixelRect{72, 48, 28, 2}));
  // A rectangle within 5/4 of the target goes whole, unless it exceeds the cap.
  EXPECT_EQ(cut_front({0, 0, 100, 12}, 1000, 1u << 20).piece, (PixelRect{0, 0, 100, 12}));
  EXPECT_EQ(cut_front({0, 0, 100, 12}, 1000, 1000).piece, (PixelRect{0, 0, 100, 10}));
}
