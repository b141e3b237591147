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
//
// Speed (docs/bvh.md has the figures): each triangle is one 32-byte box record that the build
// partitions in place, so every pass reads memory in order instead of through an index; all
// three axes are binned in one pass with 4-wide vector operations; a split's child bounds come
// from its bins and its child centroid bounds from the partition pass, so no node re-reads its
// triangles just to bound them; nodes with few triangles bin only the bins they touch. None of
// this changes a split decision: the bins, costs and tie-breaks are those of a plain 32-bin
// sweep (test_bvh compares against one).
#include "bvh_build.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <utility>

#include <emmintrin.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

namespace raio {
namespace {

constexpr int kBins = 32;
constexpr float kTraversalCost = 1.0f;  // relative to one triangle test
constexpr float kIntersectCost = 1.0f;
constexpr std::uint32_t kParallelGrain = 4096;   // below this a node's subtree is built serially
constexpr std::uint32_t kParallelBin = 1u << 16;  // at and above this a node bins in parallel
constexpr std::uint32_t kSparseBin = 32;          // at and below this only touched bins exist

// GCC/Clang vector extensions (the same types as SSE's __m128 and __m128i lanes).
typedef float f4 __attribute__((vector_size(16)));
typedef std::int32_t i4 __attribute__((vector_size(16)));

// a < b ? a : b per lane (minps), which is what glm::min(b, a) returns, signed zeros included;
// written with SSE (x86-64's baseline) because GCC does not always find minps in the ternary.
inline f4 vmin(f4 a, f4 b) { return _mm_min_ps(a, b); }
inline f4 vmax(f4 a, f4 b) { return _mm_max_ps(a, b); }

constexpr f4 kInf = {INFINITY, INFINITY, INFINITY, INFINITY};

// Lane w is 0 in every triangle record, so it stays finite (and ignored) everywhere.
struct Box {
  f4 lo = kInf;
  f4 hi = -kInf;
  void grow(const Box& b) {
    lo = vmin(b.lo, lo);
    hi = vmax(b.hi, hi);
  }
  void grow(f4 p) {
    lo = vmin(p, lo);
    hi = vmax(p, hi);
  }
  f4 centroid() const { return 0.5f * (lo + hi); }
  // Half the surface area; 0 for an empty box (never NaN from inf - inf).
  float half_area() const {
    if (!(lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2])) return 0.0f;
    return filled_half_area();
  }
  // The same for a box known to hold a triangle: (x y + y z) + z x, one vector multiply.
  float filled_half_area() const {
    f4 d = hi - lo;
    f4 p = d * __builtin_shufflevector(d, d, 1, 2, 0, 3);
    return (p[0] + p[1]) + p[2];
  }
};

// Bin index on each axis: (c - lo) * scale clamped to [0, kBins - 1], NaN (0 * inf) to 0.
inline i4 bin_of(f4 c, f4 lo, f4 scale) {
  constexpr f4 zero = {0, 0, 0, 0};
  constexpr f4 last = {kBins - 1, kBins - 1, kBins - 1, kBins - 1};
  f4 f = vmax((c - lo) * scale, zero);  // NaN > 0 is false: NaN becomes 0
  return __builtin_convertvector(vmin(f, last), i4);
}

// The three indices (0..31) as bytes 0..2; byte 3 (lane w: 0 * inf clamped) is 0.
inline std::uint32_t pack(i4 k) {
  __m128i w = _mm_packs_epi32(__m128i(k), __m128i(k));
  return std::uint32_t(_mm_cvtsi128_si32(_mm_packus_epi16(w, w)));
}

// Bin k of axis a at [a * kBins + k].
struct Bins {
  Box box[3 * kBins];
  std::uint32_t count[3 * kBins] = {};
  void add(const Box& p, i4 k) {
    i4 at = k + i4{0, kBins, 2 * kBins, 0};  // one vector add for the three indices
    for (int a = 0; a < 3; ++a) {
      box[at[a]].grow(p);
      ++count[at[a]];
    }
  }
  void merge(const Bins& o) {
    for (int i = 0; i < 3 * kBins; ++i) {
      box[i].grow(o.box[i]);
      count[i] += o.count[i];
    }
  }
};

// The non-empty bins of one axis, in bin order. Only the first m entries are ever written or
// read, so the arrays stay uninitialised (a node's fixed cost matters: most nodes are small).
struct Axis {
  std::uint32_t m = 0;
  std::uint8_t bin[kBins];
  std::uint32_t count[kBins];
  f4 lo[kBins], hi[kBins];
  Box box(std::uint32_t j) const { return Box{lo[j], hi[j]}; }
};

struct Split {
  std::uint32_t mid = 0;  // 0: make a leaf
  Box nb[2], cb[2];       // bounds and centroid bounds of the two children
};

std::uint32_t ceil_log2(std::uint32_t n) {
  std::uint32_t r = 0;
  while ((1ull << r) < n) ++r;
  return r;
}

class Builder {
 public:
  explicit Builder(std::span<const gpu::Triangle> tris) : n_(std::uint32_t(tris.size())) {
    prims_.resize(n_);
    ids_.resize(n_);
    using P = std::pair<Box, Box>;
    auto load = [](const glm::vec3& v) { return f4{v.x, v.y, v.z, 0.0f}; };
    P root = tbb::parallel_reduce(
        tbb::blocked_range<std::uint32_t>(0, n_, 1 << 14), P{},
        [&](const tbb::blocked_range<std::uint32_t>& r, P acc) {
          for (std::uint32_t i = r.begin(); i != r.end(); ++i) {
            Box b;
            b.grow(load(tris[i].v0));
            b.grow(load(tris[i].v1));
            b.grow(load(tris[i].v2));
            prims_[i] = b;
            ids_[i] = i;
            acc.first.grow(b);
            acc.second.grow(b.centroid());
          }
          return acc;
        },
        [](P x, const P& y) {
          x.first.grow(y.first);
          x.second.grow(y.second);
          return x;
        });
    root_nb_ = root.first;
    root_cb_ = root.second;
    // Default-initialised (not zeroed): only slots the tree uses are ever touched.
    slots_.reset(new gpu::BvhNode[2 * std::size_t(n_) - 1]);
    kbin_.reset(new std::uint32_t[n_]);
  }

  // Returns the number of nodes.
  std::uint32_t build() { return node(0, n_, 0, 1, 0, root_nb_, root_cb_); }

  const gpu::BvhNode* slots() const { return slots_.get(); }
  std::vector<std::uint32_t>& order() { return ids_; }

 private:
  // Bounds of the triangles and of their centroids over [b, e).
  std::pair<Box, Box> range_bounds(std::uint32_t b, std::uint32_t e) const {
    std::pair<Box, Box> r;
    for (std::uint32_t i = b; i != e; ++i) {
      r.first.grow(prims_[i]);
      r.second.grow(prims_[i].centroid());
    }
    return r;
  }

  // Also keeps each triangle's three bin indices, which the partition then reads back.
  // Long ranges alternate between two sets of bins: neighbouring triangles tend to fall in the
  // same bins, and one set would make every update wait for the previous one.
  void bin_serial(std::uint32_t b, std::uint32_t e, f4 lo, f4 scale, Bins& bins) {
    if (e - b >= 1024) {
      Bins odd;
      for (; b + 1 < e; b += 2) {
        const Box& p = prims_[b];
        const Box& q = prims_[b + 1];
        i4 kp = bin_of(p.centroid(), lo, scale), kq = bin_of(q.centroid(), lo, scale);
        bins.add(p, kp);
        odd.add(q, kq);
        kbin_[b] = pack(kp);
        kbin_[b + 1] = pack(kq);
      }
      bins.merge(odd);
    }
    for (std::uint32_t i = b; i != e; ++i) {
      const Box& p = prims_[i];
      i4 k = bin_of(p.centroid(), lo, scale);
      bins.add(p, k);
      kbin_[i] = pack(k);
    }
  }

  // Dense bins of [b, e) on all three axes, compacted to their non-empty bins.
  void bin_dense(std::uint32_t b, std::uint32_t e, f4 lo, f4 scale, Axis ax[3]) {
    Bins bins;
    if (e - b < kParallelBin) {
      bin_serial(b, e, lo, scale, bins);
    } else {
      bins = tbb::parallel_reduce(
          tbb::blocked_range<std::uint32_t>(b, e, kParallelGrain), Bins{},
          [&](const tbb::blocked_range<std::uint32_t>& r, Bins acc) {
            bin_serial(r.begin(), r.end(), lo, scale, acc);
            return acc;
          },
          [](Bins x, const Bins& y) {
            x.merge(y);
            return x;
          });
    }
    for (int a = 0; a < 3; ++a) {
      Axis& A = ax[a];
      for (int k = 0; k < kBins; ++k)
        if (std::uint32_t c = bins.count[a * kBins + k]) {
          A.bin[A.m] = std::uint8_t(k);
          A.count[A.m] = c;
          A.lo[A.m] = bins.box[a * kBins + k].lo;
          A.hi[A.m++] = bins.box[a * kBins + k].hi;
        }
    }
  }

  // Same bins for a small node, touching only the bins its triangles fall in.
  void bin_sparse(std::uint32_t b, std::uint32_t e, f4 lo, f4 scale, Axis ax[3]) {
    i4 k[kSparseBin];
    std::uint32_t mask[3] = {0, 0, 0};
    for (std::uint32_t i = b; i != e; ++i) {
      i4 ki = bin_of(prims_[i].centroid(), lo, scale);
      k[i - b] = ki;
      kbin_[i] = pack(ki);
      for (int a = 0; a < 3; ++a) mask[a] |= 1u << ki[a];
    }
    for (int a = 0; a < 3; ++a) {
      Axis& A = ax[a];
      std::uint8_t slot[kBins];
      A.m = 0;
      for (std::uint32_t bits = mask[a]; bits; bits &= bits - 1) {
        int kb = std::countr_zero(bits);
        slot[kb] = std::uint8_t(A.m);
        A.bin[A.m] = std::uint8_t(kb);
        A.count[A.m] = 0;
        A.lo[A.m] = kInf;
        A.hi[A.m++] = -kInf;
      }
      for (std::uint32_t i = b; i != e; ++i) {
        std::uint32_t j = slot[k[i - b][a]];
        A.lo[j] = vmin(prims_[i].lo, A.lo[j]);
        A.hi[j] = vmax(prims_[i].hi, A.hi[j]);
        ++A.count[j];
      }
    }
  }

  // Splits [b, e) at its midpoint, ordered along the widest centroid axis when there is one
  // (ties in position by load order, so the halves do not depend on the current order).
  std::uint32_t median_split(std::uint32_t b, std::uint32_t e, const Box& cb, Split& s) {
    std::uint32_t n = e - b, mid = b + n / 2;
    f4 ext = cb.hi - cb.lo;
    int axis = (ext[0] >= ext[1] && ext[0] >= ext[2]) ? 0 : (ext[1] >= ext[2] ? 1 : 2);
    if (ext[axis] > 0.0f) {
      std::vector<std::uint32_t> perm(n);
      std::iota(perm.begin(), perm.end(), b);
      std::nth_element(perm.begin(), perm.begin() + n / 2, perm.end(), [&](std::uint32_t x, std::uint32_t y) {
        float cx = prims_[x].centroid()[axis], cy = prims_[y].centroid()[axis];
        return cx < cy || (cx == cy && ids_[x] < ids_[y]);
      });
      std::vector<Box> p(n);
      std::vector<std::uint32_t> id(n);
      for (std::uint32_t i = 0; i < n; ++i) {
        p[i] = prims_[perm[i]];
        id[i] = ids_[perm[i]];
      }
      std::copy(p.begin(), p.end(), prims_.begin() + b);
      std::copy(id.begin(), id.end(), ids_.begin() + b);
    }
    std::tie(s.nb[0], s.cb[0]) = range_bounds(b, mid);
    std::tie(s.nb[1], s.cb[1]) = range_bounds(mid, e);
    return s.mid = mid;
  }

  // Moves the triangles of bin <= k on `axis` (as binning left them in kbin_) to the front;
  // also bounds both sides' centroids. Each position is classified once, before any swap
  // moves another triangle there, so kbin_ need not move with the triangles.
  std::uint32_t partition(std::uint32_t b, std::uint32_t e, int axis, std::uint32_t k, Split& s) {
    std::uint32_t i = b, j = e;  // [b, i) left, [j, e) right
    int shift = 8 * axis;
    auto left = [&](std::uint32_t at, f4& c) {
      c = prims_[at].centroid();
      return ((kbin_[at] >> shift) & 0xffu) <= k;
    };
    f4 c{};
    while (true) {
      while (i < j && left(i, c)) {
        s.cb[0].grow(c);
        ++i;
      }
      if (i == j) break;
      f4 ci = c;  // prims_[i] belongs right
      --j;
      while (i < j && !left(j, c)) {
        s.cb[1].grow(c);
        --j;
      }
      s.cb[1].grow(ci);
      if (i == j) break;
      s.cb[0].grow(c);  // prims_[j] belongs left
      std::swap(prims_[i], prims_[j]);
      std::swap(ids_[i], ids_[j]);
      ++i;
    }
    return i;
  }

  // Fills s (s.mid == 0 for "make a leaf").
  void choose_split(std::uint32_t b, std::uint32_t e, std::uint32_t depth, const Box& nb, const Box& cb,
                    Split& s) {
    std::uint32_t n = e - b;
    f4 ext = cb.hi - cb.lo;
    bool flat = !(ext[0] > 0.0f) && !(ext[1] > 0.0f) && !(ext[2] > 0.0f);
    if (flat || depth + ceil_log2(n) >= kBvhMaxDepth) {
      if (n > kBvhMaxLeaf) median_split(b, e, cb, s);
      return;
    }
    constexpr f4 bins4 = {kBins, kBins, kBins, kBins};
    f4 scale = bins4 / ext;  // inf on flat axes: those are skipped
    Axis ax[3];
    if (n <= kSparseBin)
      bin_sparse(b, e, cb.lo, scale, ax);
    else
      bin_dense(b, e, cb.lo, scale, ax);
    // The sweep over non-empty bins: a split after an empty bin costs what the split after the
    // last non-empty bin before it costs, and the first of equal costs wins, so this picks what
    // a sweep over all kBins - 1 planes picks.
    float best = INFINITY;
    int best_axis = -1, best_k = -1;
    for (int a = 0; a < 3; ++a) {
      if (!(ext[a] > 0.0f)) continue;
      const Axis& A = ax[a];
      if (A.m < 2) continue;
      f4 right_lo[kBins], right_hi[kBins];
      float right_area[kBins];
      std::uint32_t right_count[kBins];
      Box acc;
      std::uint32_t cnt = 0;
      for (std::uint32_t j = A.m - 1; j > 0; --j) {
        acc.grow(A.box(j));
        cnt += A.count[j];
        right_lo[j] = acc.lo;
        right_hi[j] = acc.hi;
        right_area[j] = acc.filled_half_area();  // bins in Axis are never empty
        right_count[j] = cnt;
      }
      acc = Box{};
      cnt = 0;
      for (std::uint32_t j = 0; j + 1 < A.m; ++j) {
        acc.grow(A.box(j));
        cnt += A.count[j];
        float c = acc.filled_half_area() * float(cnt) + right_area[j + 1] * float(right_count[j + 1]);
        if (c < best) {
          best = c;
          best_axis = a;
          best_k = A.bin[j];
          s.nb[0] = acc;
          s.nb[1] = Box{right_lo[j + 1], right_hi[j + 1]};
        }
      }
    }
    float area = nb.half_area();
    float leaf_cost = kIntersectCost * area * float(n);
    float split_cost = kTraversalCost * area + kIntersectCost * best;
    if (best_axis < 0) {
      if (n > kBvhMaxLeaf) median_split(b, e, cb, s);
      return;
    }
    if (n <= kBvhMaxLeaf && !(split_cost < leaf_cost)) return;
    std::uint32_t mid = partition(b, e, best_axis, std::uint32_t(best_k), s);
    if (mid == b || mid == e) {  // bins and partition disagreed (they use the same bin_of)
      median_split(b, e, cb, s);
      return;
    }
    s.mid = mid;
  }

  // Builds [b, e) into slot `slot`; its descendants own slots [base, base + 2n - 2). Returns
  // the number of nodes of the subtree.
  std::uint32_t node(std::uint32_t b, std::uint32_t e, std::uint32_t slot, std::uint32_t base, std::uint32_t depth,
            const Box& nb, const Box& cb) {
    gpu::BvhNode& out = slots_[slot];
    out.bmin = glm::vec3(nb.lo[0], nb.lo[1], nb.lo[2]);
    out.bmax = glm::vec3(nb.hi[0], nb.hi[1], nb.hi[2]);
    std::uint32_t n = e - b;
    Split s;
    if (n > 1) choose_split(b, e, depth, nb, cb, s);
    if (s.mid == 0) {
      out.child_or_first = b;
      out.count = n;
      return 1;
    }
    std::uint32_t mid = s.mid;
    out.child_or_first = base;
    out.count = 0;
    std::uint32_t nl = mid - b;
    std::uint32_t nodes[2];
    auto left = [&] { nodes[0] = node(b, mid, base, base + 2, depth + 1, s.nb[0], s.cb[0]); };
    auto right = [&] { nodes[1] = node(mid, e, base + 1, base + 2 * nl, depth + 1, s.nb[1], s.cb[1]); };
    if (n >= kParallelGrain)
      tbb::parallel_invoke(left, right);
    else {
      left();
      right();
    }
    return 1 + nodes[0] + nodes[1];
  }

  std::uint32_t n_;
  std::vector<Box> prims_;          // triangle boxes, partitioned in place
  std::vector<std::uint32_t> ids_;  // ids_[i]: input index of prims_[i]
  std::unique_ptr<std::uint32_t[]> kbin_;  // bin indices of position i in the node binned last
  Box root_nb_, root_cb_;
  std::unique_ptr<gpu::BvhNode[]> slots_;
};

float half_area(const gpu::BvhNode& n) {
  glm::vec3 d = n.bmax - n.bmin;
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

// Depth-first renumbering with each sibling pair adjacent; fills the statistics.
std::vector<gpu::BvhNode> compact(const gpu::BvhNode* slots, std::uint32_t n_nodes, BvhStats& st) {
  std::vector<gpu::BvhNode> out;
  out.reserve(n_nodes);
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
  return out;
}

}  // namespace

BvhBuildResult build_bvh(std::span<const gpu::Triangle> triangles) {
  auto t0 = std::chrono::steady_clock::now();
  BvhBuildResult r;
  if (triangles.empty()) return r;
  Builder b(triangles);
  std::uint32_t n_nodes = b.build();
  r.nodes = compact(b.slots(), n_nodes, r.stats);
  r.order = std::move(b.order());
  r.stats.build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace raio
