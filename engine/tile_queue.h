// Rectangles of a frame still to render, and how a piece of the wanted size is cut off one:
// whole rows of the rectangle when two rows fit (even row counts, so the Vulkan raygen's 4x2
// blocks apply), else the first columns of its first two rows. Every piece is a rectangle and
// the pieces cover the pool's rectangles exactly once.
#pragma once
#include <cstddef>
#include <deque>

#include "pixel_rect.h"

namespace raio {

class TilePool {
 public:
  void push_back(const PixelRect& r);
  void push_front(const PixelRect& r);
  bool empty() const { return rects_.empty(); }
  std::size_t pixels() const { return pixels_; }
  std::size_t size() const { return rects_.size(); }
  // A piece of about `target` pixels (never more than `cap`) from the front rectangle: all of
  // it when it holds at most 5/4 of the target (and fits the cap). The pool must not be empty.
  PixelRect take_front(std::size_t target, std::size_t cap);
  // The same from the far end: the last rectangle's last rows or columns (a steal).
  PixelRect take_back(std::size_t target, std::size_t cap);
  void clear();

 private:
  std::deque<PixelRect> rects_;
  std::size_t pixels_ = 0;
};

// Splits r into pieces as take_front would, for tests and the slab split: the first piece of
// about `target` pixels and what remains, in order (one or two rectangles).
struct Cut {
  PixelRect piece;
  PixelRect rest[2];
};
Cut cut_front(const PixelRect& r, std::size_t target, std::size_t cap);
Cut cut_back(const PixelRect& r, std::size_t target, std::size_t cap);

}  // namespace raio
