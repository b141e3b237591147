// Binned SAH (32 bins, all three axes) over triangle centroids, top-down. Robustness rules:
// - a node whose centroids coincide (identical or all-degenerate triangles) cannot be split
//   by position, so it is halved by index until leaves fit kBvhMaxLeaf;
// - when depth + ceil(log2 n) reaches kBvhMaxDepth, the node is split at the object median,
//   which keeps depth + ceil(log2 n) constant, so no leaf ever lies deeper than kBvhMaxDepth
//   however lopsided the SAH splits above were;
// - bin indices are computed so that NaN or infinite scales (tiny extents) clamp, never UB.
// Node slots are assigned deterministically (a subtree of n triangles owns 2n - 2 slots below
// its root), so the parallel build gives the same tree for any thread count; a serial pass then
// compacts the slots depth-first with sibling pairs adjacent.
#include "bvh_build.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

namespace raio {
namespace {

constexpr int kBins = 32;
constexpr float kTraversalCost = 1.0f;  // relative to one triangle test
constexpr float kIntersectCost = 1.0f;
constexpr std::uint32_t kParallelGrain = 4096;  // below this a node is built serially

struct Box {
  glm::vec3 lo{INFINITY};
  glm::vec3 hi{-INFINITY};
  void grow(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  void grow(const Box& b) {
    lo = glm::min(lo, b.lo);
    hi = glm::max(hi, b.hi);
  }
  // Half the surface area; 0 for an empty box (never NaN from inf - inf).
  float half_area() const {
    if (!(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z)) return 0.0f;
    glm::vec3 d = hi - lo;
    return d.x * d.y + d.y * d.z + d.z * d.x;
  }
};

struct Bins {
  Box box[3][kBins];
  std::uint32_t count[3][kBins] = {};
};

std::uint32_t ceil_log2(std::uint32_t n) {
  std::uint32_t r = 0;
  while ((1ull << r) < n) ++r;
  return r;
}

class Builder {
 public:
  explicit Builder(std::span<const gpu::Triangle> tris) : n_(std::uint32_t(tris.size())) {
    bounds_.resize(n_);
    centroid_.resize(n_);
    idx_.resize(n_);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, n_, 1 << 14), [&](auto r) {
      for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
        Box b;
        b.grow(tris[i].v0);
        b.grow(tris[i].v1);
        b.grow(tris[i].v2);
        bounds_[i] = b;
        centroid_[i] = 0.5f * (b.lo + b.hi);
        idx_[i] = i;
      }
    });
    slots_.assign(2 * std::size_t(n_) - 1, gpu::BvhNode{});
  }

  void build() { node(0, n_, 0, 1, 0); }

  std::vector<gpu::BvhNode>& slots() { return slots_; }
  std::vector<std::uint32_t>& order() { return idx_; }

 private:
  // Bounds of the triangles and of their centroids over idx_[b, e).
  std::pair<Box, Box> range_bounds(std::uint32_t b, std::uint32_t e) const {
    using P = std::pair<Box, Box>;
    auto body = [&](const tbb::blocked_range<std::uint32_t>& r, P acc) {
      for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
        acc.first.grow(bounds_[idx_[i]]);
        acc.second.grow(centroid_[idx_[i]]);
      }
      return acc;
    };
    if (e - b < kParallelGrain) return body(tbb::blocked_range<std::uint32_t>(b, e), P{});
    return tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(b, e, kParallelGrain), P{}, body, [](P x, const P& y) {
          x.first.grow(y.first);
          x.second.grow(y.second);
          return x;
        });
  }

  static int bin_of(float c, float cmin, float scale) {
    float f = (c - cmin) * scale;
    if (!(f >= 0.0f)) f = 0.0f;  // NaN (0 * inf) and rounding below zero
    f = std::min(f, float(kBins - 1));
    return int(f);
  }

  Bins bin(std::uint32_t b, std::uint32_t e, const Box& cb) const {
    glm::vec3 ext = cb.hi - cb.lo;
    glm::vec3 scale = glm::vec3(float(kBins)) / ext;  // inf on flat axes: those are skipped
    auto body = [&](const tbb::blocked_range<std::uint32_t>& r, Bins acc) {
      for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
        std::uint32_t p = idx_[i];
        for (int a = 0; a < 3; ++a) {
          if (!(ext[a] > 0.0f)) continue;
          int k = bin_of(centroid_[p][a], cb.lo[a], scale[a]);
          acc.box[a][k].grow(bounds_[p]);
          ++acc.count[a][k];
        }
      }
      return acc;
    };
    if (e - b < kParallelGrain) return body(tbb::blocked_range<std::uint32_t>(b, e), Bins{});
    return tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(b, e, kParallelGrain), Bins{}, body,
        [](Bins x, const Bins& y) {
          for (int a = 0; a < 3; ++a)
            for (int k = 0; k < kBins; ++k) {
              x.box[a][k].grow(y.box[a][k]);
              x.count[a][k] += y.count[a][k];
            }
          return x;
        });
  }

  // Splits [b, e) at its midpoint, ordered along the widest centroid axis when there is one.
  std::uint32_t median_split(std::uint32_t b, std::uint32_t e, const Box& cb) {
    std::uint32_t mid = b + (e - b) / 2;
    glm::vec3 ext = cb.hi - cb.lo;
    int axis = (ext.x >= ext.y && ext.x >= ext.z) ? 0 : (ext.y >= ext.z ? 1 : 2);
    if (ext[axis] > 0.0f) {
      std::nth_element(idx_.begin() + b, idx_.begin() + mid, idx_.begin() + e,
                       [&](std::uint32_t x, std::uint32_t y) {
                         float cx = centroid_[x][axis], cy = centroid_[y][axis];
                         return cx < cy || (cx == cy && x < y);
                       });
    }
    return mid;
  }

  // Returns the split position, or 0 for "make a leaf".
  std::uint32_t choose_split(std::uint32_t b, std::uint32_t e, std::uint32_t depth,
                             const Box& nb, const Box& cb) {
    std::uint32_t n = e - b;
    glm::vec3 ext = cb.hi - cb.lo;
    bool flat = !(ext.x > 0.0f) && !(ext.y > 0.0f) && !(ext.z > 0.0f);
    if (flat || depth + ceil_log2(n) >= kBvhMaxDepth) {
      if (n <= kBvhMaxLeaf) return 0;
      return median_split(b, e, cb);
    }
    Bins bins = bin(b, e, cb);
    float best = INFINITY;
    int best_axis = -1, best_k = -1;
    for (int a = 0; a < 3; ++a) {
      if (!(ext[a] > 0.0f)) continue;
      float right_area[kBins];
      std::uint32_t right_count[kBins];
      Box acc;
      std::uint32_t cnt = 0;
      for (int k = kBins - 1; k > 0; --k) {
        acc.grow(bins.box[a][k]);
        cnt += bins.count[a][k];
        right_area[k] = acc.half_area();
        right_count[k] = cnt;
      }
      acc = Box{};
      cnt = 0;
      for (int k = 0; k < kBins - 1; ++k) {
        acc.grow(bins.box[a][k]);
        cnt += bins.count[a][k];
        if (cnt == 0 || right_count[k + 1] == 0) continue;
        float c = acc.half_area() * float(cnt) + right_area[k + 1] * float(right_count[k + 1]);
        if (c < best) {
          best = c;
          best_axis = a;
          best_k = k;
        }
      }
    }
    float area = nb.half_area();
    float leaf_cost = kIntersectCost * area * float(n);
    float split_cost = kTraversalCost * area + kIntersectCost * best;
    if (best_axis < 0) return n <= kBvhMaxLeaf ? 0 : median_split(b, e, cb);
    if (n <= kBvhMaxLeaf && !(split_cost < leaf_cost)) return 0;
    float scale = float(kBins) / ext[best_axis];
    auto it = std::partition(idx_.begin() + b, idx_.begin() + e, [&](std::uint32_t p) {
      return bin_of(centroid_[p][best_axis], cb.lo[best_axis], scale) <= best_k;
    });
    std::uint32_t mid = std::uint32_t(it - idx_.begin());
    if (mid == b || mid == e) return median_split(b, e, cb);  // bins and partition disagreed
    return mid;
  }

  // Builds idx_[b, e) into slot `slot`; its descendants own slots [base, base + 2n - 2).
  void node(std::uint32_t b, std::uint32_t e, std::uint32_t slot, std::uint32_t base,
            std::uint32_t depth) {
    auto [nb, cb] = range_bounds(b, e);
    gpu::BvhNode& out = slots_[slot];
    out.bmin = nb.lo;
    out.bmax = nb.hi;
    std::uint32_t n = e - b;
    std::uint32_t mid = n > 1 ? choose_split(b, e, depth, nb, cb) : 0;
    if (mid == 0) {
      out.child_or_first = b;
      out.count = n;
      return;
    }
    out.child_or_first = base;
    out.count = 0;
    std::uint32_t nl = mid - b;
    auto left = [&] { node(b, mid, base, base + 2, depth + 1); };
    auto right = [&] { node(mid, e, base + 1, base + 2 * nl, depth + 1); };
    if (n >= kParallelGrain)
      tbb::parallel_invoke(left, right);
    else {
      left();
      right();
    }
  }

  std::uint32_t n_;
  std::vector<Box> bounds_;
  std::vector<glm::vec3> centroid_;
  std::vector<std::uint32_t> idx_;
  std::vector<gpu::BvhNode> slots_;
};

float half_area(const gpu::BvhNode& n) {
  glm::vec3 d = n.bmax - n.bmin;
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

// Depth-first renumbering with each sibling pair adjacent; fills the statistics.
std::vector<gpu::BvhNode> compact(const std::vector<gpu::BvhNode>& slots, BvhStats& st) {
  std::vector<gpu::BvhNode> out;
  out.reserve(slots.size());
  out.push_back(slots[0]);
  struct Item {
    std::uint32_t old_idx, new_idx, depth;
  };
  std::vector<Item> stack{{0, 0, 0}};
  double root_area = std::max(double(half_area(slots[0])), 1e-30);
  double sah = 0.0;
  while (!stack.empty()) {
    Item it = stack.back();
    stack.pop_back();
    const gpu::BvhNode& n = slots[it.old_idx];
    double rel = double(half_area(n)) / root_area;
    st.depth = std::max(st.depth, it.depth);
    if (n.count > 0) {
      ++st.leaves;
      sah += rel * kIntersectCost * n.count;
      continue;
    }
    sah += rel * kTraversalCost;
    std::uint32_t p = std::uint32_t(out.size());
    out.push_back(slots[n.child_or_first]);
    out.push_back(slots[n.child_or_first + 1]);
    out[it.new_idx].child_or_first = p;
    stack.push_back({n.child_or_first + 1, p + 1, it.depth + 1});
    stack.push_back({n.child_or_first, p, it.depth + 1});
  }
  st.nodes = std::uint32_t(out.size());
  st.sah_cost = sah;
  out.shrink_to_fit();
  return out;
}

}  // namespace

BvhBuildResult build_bvh(std::span<const gpu::Triangle> triangles) {
  auto t0 = std::chrono::steady_clock::now();
  BvhBuildResult r;
  if (triangles.empty()) return r;
  Builder b(triangles);
  b.build();
  r.nodes = compact(b.slots(), r.stats);
  r.order = std::move(b.order());
  r.stats.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace raio
