#include "tile_queue.h"

#include <algorithm>

namespace raio {
namespace {

// Rows and columns of a piece of about `target` pixels out of r (target >= 1, r.w > 0).
struct Shape {
  std::uint32_t rows = 0, cols = 0;
};
Shape shape_of(const PixelRect& r, std::size_t target) {
  Shape s;
  if (r.w <= target) {
    std::size_t rows = target / r.w;
    if (rows >= 2) rows &= ~std::size_t(1);
    s.rows = std::uint32_t(std::min<std::size_t>(rows, r.h));
    s.cols = r.w;
    return s;
  }
  s.rows = std::min<std::uint32_t>(r.h, target >= 8 ? 2u : 1u);
  std::size_t cols = target / s.rows;
  if (cols >= 4) cols &= ~std::size_t(3);
  s.cols = std::uint32_t(std::clamp<std::size_t>(cols, 1, r.w));
  return s;
}

bool whole(const PixelRect& r, std::size_t target, std::size_t cap) {
  return r.pixels() <= cap && r.pixels() <= target + target / 4;
}

// The back cut is the front cut turned about the rectangle's centre: the same shape, from the
// bottom-right corner.
Cut cut(const PixelRect& r, std::size_t target, std::size_t cap, bool from_back) {
  target = std::max<std::size_t>(1, std::min(target, cap));
  Cut c;
  if (whole(r, target, cap)) {
    c.piece = r;
    return c;
  }
  const Shape s = shape_of(r, target);
  if (!from_back) {
    c.piece = {r.x, r.y, s.cols, s.rows};
    if (s.cols < r.w) c.rest[0] = {r.x + s.cols, r.y, r.w - s.cols, s.rows};
    if (s.rows < r.h) c.rest[1] = {r.x, r.y + s.rows, r.w, r.h - s.rows};
    return c;
  }
  const std::uint32_t y = r.y + r.h - s.rows;
  c.piece = {r.x + r.w - s.cols, y, s.cols, s.rows};
  if (s.rows < r.h) c.rest[0] = {r.x, r.y, r.w, r.h - s.rows};
  if (s.cols < r.w) c.rest[1] = {r.x, y, r.w - s.cols, s.rows};
  return c;
}

}  // namespace

Cut cut_front(const PixelRect& r, std::size_t target, std::size_t cap) { return cut(r, target, cap, false); }

Cut cut_back(const PixelRect& r, std::size_t target, std::size_t cap) { return cut(r, target, cap, true); }

void TilePool::push_back(const PixelRect& r) {
  if (r.empty()) return;
  rects_.push_back(r);
  pixels_ += r.pixels();
}

void TilePool::push_front(const PixelRect& r) {
  if (r.empty()) return;
  rects_.push_front(r);
  pixels_ += r.pixels();
}

PixelRect TilePool::take_front(std::size_t target, std::size_t cap) {
  const PixelRect r = rects_.front();
  rects_.pop_front();
  pixels_ -= r.pixels();
  const Cut c = cut_front(r, target, cap);
  push_front(c.rest[1]);
  push_front(c.rest[0]);
  return c.piece;
}

PixelRect TilePool::take_back(std::size_t target, std::size_t cap) {
  const PixelRect r = rects_.back();
  rects_.pop_back();
  pixels_ -= r.pixels();
  const Cut c = cut_back(r, target, cap);
  push_back(c.rest[0]);
  push_back(c.rest[1]);
  return c.piece;
}

void TilePool::clear() {
  rects_.clear();
  pixels_ = 0;
}

}  // namespace raio
