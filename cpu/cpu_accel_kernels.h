// Traversal and leaf kernels of the CPU layout, written once over a SIMD policy V (V::W lanes:
// SseV in cpu_accel.cpp, Avx2V in cpu_accel_avx2.cpp, which includes this under an AVX2 target
// pragma). Instantiate only with a policy type of internal linkage, so that code compiled for
// AVX2 can never be linked in for the SSE2 path.
//
// Why hits are the shared traversal's, bit for bit:
// - the box test repeats intersect_box's exact operations (subtract, multiply, min/max, pad),
//   and every wide child box is a binary node box, so the monotonicity argument of
//   traverse.h (hit_in_box) still guarantees that no accepted hit is culled;
// - a popped entry is skipped iff tnear > (hit.t * margin) * pad, which is exactly when the
//   shared re-test on pop would fail (min and the rounded product commute);
// - a wide leaf may be a whole binary subtree of a few triangles: it tests a superset of what
//   the binary traversal tests there, inside a box that still contains each triangle's box,
//   and the closest hit does not depend on which extra triangles are tested or in what order
//   (smallest t, ties to the lowest Triangle.id);
// - the triangle test runs intersect_watertight's float operations lane for lane in the same
//   order (no FMA: neither SSE2 nor the AVX2 target has it), with every reject condition in
//   the scalar code's own form (x <= 0 || x >= y, not its negation), so NaN lanes, signed
//   zeros and every rounded value come out as there;
// - within a leaf, lanes are accepted in list order with list_closest's bound: the SIMD test
//   runs against the bound at the start of the group, and each candidate lane is re-checked
//   against the bound as lowered by the lanes before it; hit_in_box runs lane-wise (same
//   operations, in_box_w) and ties go through the shared closer_hit;
// - a hit on a filtered triangle (GroupFilter: a single-sided back, an alpha cut-out) counts
//   only if the shared hit_counts says so, called with the scene's own Triangle, the ray's
//   direction and the lane's u and v (the values the shared code computes), after the same
//   checks list_closest makes first (closer_hit) or none (list_any), and culling for closest-hit
//   queries only. hit_counts depends on the ray and the triangle alone, so the filtered hits
//   are the shared code's, and so is the smallest of them; a lowered bound is always an
//   accepted hit's, as there.
#pragma once
#include "cpu_accel_layout.h"
#include "kernels/shared/traverse.h"

namespace raio::cpu::kernels {

template <class V>
struct Ray {
  typename V::R o[3], inv[3];      // for boxes
  typename V::R rx[3], ry[3], rz[3];  // the shear rows of WatertightRay
  glm::vec3 org, dir, inv_s;
  int near_off[3], far_off[3];  // float offsets of each axis' near and far planes in a node
};

// Filled in place: the struct is large (15 vectors) and a copy per ray shows in profiles.
template <class V>
inline void init_ray(Ray<V>& r, glm::vec3 org, glm::vec3 dir) {
  gpu::WatertightRay wr = gpu::watertight_setup(dir);
  r.org = org;
  r.dir = dir;
  r.inv_s = gpu::safe_inverse(dir);
  for (int a = 0; a < 3; ++a) {
    r.o[a] = V::set1(org[a]);
    r.inv[a] = V::set1(r.inv_s[a]);
    r.rx[a] = V::set1(wr.row_x[a]);
    r.ry[a] = V::set1(wr.row_y[a]);
    r.rz[a] = V::set1(wr.row_z[a]);
    bool pos = r.inv_s[a] > 0.0f;  // safe_rcp never returns 0
    r.near_off[a] = (pos ? a : 3 + a) * V::W;
    r.far_off[a] = (pos ? 3 + a : a) * V::W;
  }
}

// intersect_box over W children at once; returns the hit mask, tnear per lane in tn. The
// near and far planes are picked once per ray by the sign of the inverse direction instead of
// min/max per node (Williams et al.): for a box with lo <= hi (every BVH box) and a nonzero
// inverse, rounding is monotone, so (lo - o) * inv <= (hi - o) * inv when inv > 0 and the
// reverse when inv < 0, and the picked value is the one min/max would return, up to the sign
// of a zero, which no comparison here or later sees.
template <class V>
inline int box_w(const NodeW<V::W>& nd, const Ray<V>& r, float tmax, float* tn_out) {
  using R = typename V::R;
  const float* base = nd.lo[0];
  R tn[3], tf[3];
  for (int a = 0; a < 3; ++a) {
    tn[a] = V::mul(V::sub(V::load(base + r.near_off[a]), r.o[a]), r.inv[a]);
    tf[a] = V::mul(V::sub(V::load(base + r.far_off[a]), r.o[a]), r.inv[a]);
  }
  R tnear = V::max(V::max(tn[0], tn[1]), V::max(tn[2], V::zero()));
  R tfar = V::mul(V::min(V::min(tf[0], tf[1]), V::min(tf[2], V::set1(tmax))), V::set1(gpu::RAIO_SLAB_PAD));
  V::store(tn_out, tnear);
  return V::movemask(V::cmple(tnear, tfar)) & ((1 << nd.n) - 1);
}

// Lane results, valid where intersect_w's mask has its bit set.
template <int W>
struct Hits {
  alignas(4 * W) float t[W];
  alignas(4 * W) float u[W];
  alignas(4 * W) float v[W];
  alignas(4 * W) float ts[W];  // t * |det| and |det|: what the tmax re-check compares
  alignas(4 * W) float ds[W];
};

template <class V>
inline typename V::R shear_dot(const typename V::R a[3], const typename V::R row[3]) {
  return V::add(V::add(V::mul(a[0], row[0]), V::mul(a[1], row[1])), V::mul(a[2], row[2]));
}

// hit_in_box for every lane at once, from the group's own copy of the vertices (the scalar
// version would fetch each Triangle): the same operations, with glm's operand order for min and
// max (glm::min(x, y) = y < x ? y : x = min_ps(y, x); likewise max), so even zero signs agree.
template <class V>
inline int in_box_w(const TriW<V::W>& g, const Ray<V>& r, typename V::R t) {
  using R = typename V::R;
  R tb = V::mul(t, V::set1(gpu::RAIO_T_MARGIN));
  R tn[3], tf[3];
  for (int a = 0; a < 3; ++a) {
    R v0 = V::load(g.v[a]), v1 = V::load(g.v[3 + a]), v2 = V::load(g.v[6 + a]);
    R lo = V::min(v2, V::min(v1, v0));
    R hi = V::max(v2, V::max(v1, v0));
    R t0 = V::mul(V::sub(lo, r.o[a]), r.inv[a]);
    R t1 = V::mul(V::sub(hi, r.o[a]), r.inv[a]);
    tn[a] = V::min(t1, t0);
    tf[a] = V::max(t1, t0);
  }
  R tnear = V::max(V::max(V::zero(), tn[2]), V::max(tn[1], tn[0]));
  R tfar = V::mul(V::min(V::min(tb, tf[2]), V::min(tf[1], tf[0])), V::set1(gpu::RAIO_SLAB_PAD));
  return V::movemask(V::cmple(tnear, tfar));
}

// Bit k set iff intersect_watertight(wr, org, lane k's vertices, tmax) and hit_in_box return
// true.
template <class V>
inline int intersect_w(const TriW<V::W>& g, const Ray<V>& r, float tmax, Hits<V::W>& out) {
  using R = typename V::R;
  const R zero = V::zero();
  R a[3], b[3], c[3];
  for (int k = 0; k < 3; ++k) {
    a[k] = V::sub(V::load(g.v[k]), r.o[k]);
    b[k] = V::sub(V::load(g.v[3 + k]), r.o[k]);
    c[k] = V::sub(V::load(g.v[6 + k]), r.o[k]);
  }
  R ax = shear_dot<V>(a, r.rx), ay = shear_dot<V>(a, r.ry);
  R bx = shear_dot<V>(b, r.rx), by = shear_dot<V>(b, r.ry);
  R cx = shear_dot<V>(c, r.rx), cy = shear_dot<V>(c, r.ry);
  R eu = V::sub(V::mul(cx, by), V::mul(cy, bx));
  R ev = V::sub(V::mul(ax, cy), V::mul(ay, cx));
  R ew = V::sub(V::mul(bx, ay), V::mul(by, ax));
  R any_neg = V::bor(V::bor(V::cmplt(eu, zero), V::cmplt(ev, zero)), V::cmplt(ew, zero));
  R any_pos = V::bor(V::bor(V::cmpgt(eu, zero), V::cmpgt(ev, zero)), V::cmpgt(ew, zero));
  R reject = V::bor(V::band(any_neg, any_pos), V::is_pad(g.prim));
  constexpr int kAll = (1 << V::W) - 1;
  if (V::movemask(reject) == kAll) return 0;
  R det = V::add(V::add(eu, ev), ew);
  reject = V::bor(reject, V::cmpeq(det, zero));
  R az = shear_dot<V>(a, r.rz), bz = shear_dot<V>(b, r.rz), cz = shear_dot<V>(c, r.rz);
  R tt = V::add(V::add(V::mul(eu, az), V::mul(ev, bz)), V::mul(ew, cz));
  // sgn = det < 0 ? -1 : 1; multiplying by it is exact, the same as flipping the sign bit.
  R sign = V::band(V::cmplt(det, zero), V::set1(-0.0f));
  R ts = V::bxor(tt, sign);
  R ds = V::bxor(det, sign);
  R tm = V::set1(tmax);
  reject = V::bor(reject, V::bor(V::cmple(ts, zero), V::cmpge(ts, V::mul(tm, ds))));
  int rej = V::movemask(reject);
  if (rej == kAll) return 0;
  R inv = V::div(V::set1(1.0f), det);
  R t = V::mul(tt, inv);
  int hit = V::movemask(V::band(V::cmpgt(t, zero), V::cmplt(t, tm))) & ~rej;
  if (hit == 0) return 0;
  V::store(out.t, t);
  V::store(out.u, V::mul(ev, inv));
  V::store(out.v, V::mul(ew, inv));
  V::store(out.ts, ts);
  V::store(out.ds, ds);
  return hit & in_box_w<V>(g, r, t);
}

// The filter bits of the leaf whose groups start at g (null where no hit is filtered).
template <int W>
inline const GroupFilter* leaf_filter(const AccelW<W>& d, const HitFilter& f, const TriW<W>* g) {
  return f.groups ? f.groups + (g - d.groups.data()) : nullptr;
}

// list_closest over a leaf's triangles, in their list order; gf: the leaf's filter bits.
template <class V>
inline void leaf_closest(const gpu::SceneView& scene, const TriW<V::W>* g, std::uint32_t ng, const Ray<V>& r,
                         gpu::HitItem& hit, const GroupFilter* gf = nullptr, std::uint32_t flags = 0) {
  for (std::uint32_t j = 0; j < ng; ++j) {
    Hits<V::W> h;
    int mask = intersect_w<V>(g[j], r, hit.t * gpu::RAIO_T_MARGIN, h);
    while (mask) {
      int k = __builtin_ctz(unsigned(mask));
      mask &= mask - 1;
      float tmax = hit.t * gpu::RAIO_T_MARGIN;  // lowered by earlier lanes?
      if (h.ts[k] >= tmax * h.ds[k] || !(h.t[k] < tmax)) continue;
      std::uint32_t i = g[j].prim[k];
      if (!gpu::closer_hit(scene, h.t[k], i, hit)) continue;
      if (gf && ((gf[j].cull | gf[j].alpha) >> k & 1u) &&
          !gpu::hit_counts(scene, flags, scene.triangles[i], r.dir, h.u[k], h.v[k], true))
        continue;
      hit.t = h.t[k];
      hit.u = h.u[k];
      hit.v = h.v[k];
      hit.prim = i;
    }
  }
}

// list_any over a leaf's triangles: any hit that is not an alpha cut-out's (shadow rays see
// the backs of single-sided triangles).
template <class V>
inline bool leaf_any(const gpu::SceneView& scene, const TriW<V::W>* g, std::uint32_t ng, const Ray<V>& r,
                     float tmax, const GroupFilter* gf = nullptr, std::uint32_t flags = 0) {
  for (std::uint32_t j = 0; j < ng; ++j) {
    Hits<V::W> h;
    int mask = intersect_w<V>(g[j], r, tmax, h);
    if (!mask) continue;
    const int masked = gf ? mask & gf[j].alpha : 0;
    if (mask & ~masked) return true;
    for (int m = masked; m; m &= m - 1) {
      int k = __builtin_ctz(unsigned(m));
      if (gpu::hit_counts(scene, flags, scene.triangles[g[j].prim[k]], r.dir, h.u[k], h.v[k], false)) return true;
    }
  }
  return false;
}

struct Entry {
  std::uint32_t child;
  float tnear;
};

// Visits children nearest first from node `start` (the root, or a subtree a packet hands over);
// Leaf(groups, n) returns true to stop. Returns true iff stopped by Leaf.
template <class V, class Tmax, class Leaf>
inline bool traverse(const AccelW<V::W>& d, const Ray<V>& r, Tmax tmax_of, Leaf leaf, std::uint32_t start = 0) {
  constexpr int W = V::W;
  Entry stack[W * gpu::RAIO_BVH_STACK];
  int sp = 0;
  std::uint32_t cur = start;  // the node being opened
  const TriW<W>* groups = d.groups.data();
  const NodeW<W>* nodes = d.nodes.data();
  while (true) {
    const NodeW<W>& nd = nodes[cur];
    alignas(4 * W) float tn[W];
    int mask = box_w<V>(nd, r, tmax_of(), tn);
    if (mask != 0) {
      std::uint32_t c;
      if ((mask & (mask - 1)) == 0) {
        c = nd.child[__builtin_ctz(unsigned(mask))];  // one child: nothing to sort or push
      } else if (__builtin_popcount(unsigned(mask)) == 2) {
        // Two, the common case: one compare, no loop.
        int k0 = __builtin_ctz(unsigned(mask));
        int k1 = __builtin_ctz(unsigned(mask & (mask - 1)));
        bool first_near = tn[k0] <= tn[k1];
        int kn = first_near ? k0 : k1, kf = first_near ? k1 : k0;
        stack[sp++] = Entry{nd.child[kf], tn[kf]};
        c = nd.child[kn];
      } else {
        // Push the hit children farthest first (insertion by decreasing tnear, straight
        // onto the stack) and take the nearest at once.
        int base = sp;
        while (mask) {
          int k = __builtin_ctz(unsigned(mask));
          mask &= mask - 1;
          Entry x{nd.child[k], tn[k]};
          int j = sp++;
          while (j > base && stack[j - 1].tnear < x.tnear) {
            stack[j] = stack[j - 1];
            --j;
          }
          stack[j] = x;
        }
        c = stack[--sp].child;
      }
      if (!(c & kLeafBit)) {
        cur = c;
        continue;
      }
      if (leaf(groups + (c & kFirstMask), (c & ~kLeafBit) >> kGroupShift)) return true;
    }
    // Pop the next entry still in reach; leaves are tested right here.
    while (true) {
      if (sp == 0) return false;
      Entry e = stack[--sp];
      if (e.tnear > tmax_of() * gpu::RAIO_SLAB_PAD) continue;
      if (!(e.child & kLeafBit)) {
        cur = e.child;
        break;
      }
      if (leaf(groups + (e.child & kFirstMask), (e.child & ~kLeafBit) >> kGroupShift)) return true;
    }
  }
}

// The two batch loops. bvh_closest tests the binary root's box first; that test is left out
// here, since the wide root's children lie inside that box and a ray that misses it misses
// them too (the slab test is monotone in the box).
template <class V>
inline void closest_batch(const AccelW<V::W>& d, const gpu::SceneView& scene, const HitFilter& f,
                          const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::RayItem& ray = rays[i];
    gpu::HitItem hit{ray.tmax, 0.0f, 0.0f, gpu::RAIO_NO_HIT};
    Ray<V> r;
    init_ray<V>(r, ray.origin, ray.dir);
    traverse<V>(
          d, r, [&] { return hit.t * gpu::RAIO_T_MARGIN; },
          [&](const TriW<V::W>* g, std::uint32_t ng) {
            leaf_closest<V>(scene, g, ng, r, hit, leaf_filter(d, f, g), f.flags);
            return false;
          });
    hits[i] = hit;
  }
}

template <class V>
inline void any_batch(const AccelW<V::W>& d, const gpu::SceneView& scene, const HitFilter& f,
                      const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::ShadowItem& s = shadows[i];
    occluded[i] = 0;
    if (!(s.tmax > 0.0f)) continue;
    Ray<V> r;
    init_ray<V>(r, s.origin, s.dir);
    float tmax = s.tmax * gpu::RAIO_T_MARGIN;
    traverse<V>(
        d, r, [&] { return tmax; },
        [&](const TriW<V::W>* g, std::uint32_t ng) {
          if (!leaf_any<V>(scene, g, ng, r, s.tmax, leaf_filter(d, f, g), f.flags)) return false;
          occluded[i] = 1;
          return true;
        });
  }
}

}  // namespace raio::cpu::kernels
