// CPU-only traversal: the binary BVH collapsed into 4-wide nodes (children's boxes in SoA, one
// SSE slab test for all four; SSE2 is baseline x86-64, so no run-time dispatch is needed),
// traversed nearest-child first, with leaf triangles tested four at a time (cpu_tri4.h). Hits
// are the shared traversal's, bit for bit:
// - the box test repeats intersect_box's exact operations (subtract, multiply, min/max, pad),
//   and every wide child box is a binary node box, so the monotonicity argument of
//   traverse.h (hit_in_box) still guarantees that no accepted hit is culled;
// - a popped entry is skipped iff tnear > (hit.t * margin) * pad, which is exactly when the
//   shared re-test on pop would fail (min and the rounded product commute);
// - a wide leaf may be a whole binary subtree of a few triangles (kMergeLeaf): it tests a
//   superset of what the binary traversal tests there, inside a box that still contains each
//   triangle's box, and the closest-hit answer does not depend on which extra triangles are
//   tested or in what order (smallest t, ties to the lowest Triangle.id);
// - within a leaf, triangles are accepted in their list order with list_closest's bound:
//   the SIMD test runs against the bound at the start of the group, and each candidate lane
//   is re-checked against the bound as lowered by the lanes before it.
#include <emmintrin.h>

#include <algorithm>

#include "cpu_accel_layout.h"
#include "cpu_intersect.h"
#include "cpu_tri4.h"
#include "engine/error.h"
#include "kernels/shared/traverse.h"

namespace raio::cpu {

namespace {

// A binary subtree of at most this many triangles becomes one wide leaf (two Tri4 groups):
// measured on gen:sphere 100k/1M against 4 (docs/bvh.md).
constexpr std::uint32_t kMergeLeaf = 8;

float area(const gpu::BvhNode& n) {
  glm::vec3 d = n.bmax - n.bmin;
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

struct Collapser {
  const std::vector<gpu::BvhNode>& bin;
  const std::vector<gpu::Triangle>& tris;
  std::vector<std::uint32_t> first, count;  // per binary node: its subtree's triangle range
  CpuAccelData& out;

  // Triangle ranges of every subtree (leaves of a subtree are contiguous: the builder
  // partitions in place). Returns false if that ever fails, and then nothing is merged.
  bool ranges(std::uint32_t b) {
    const gpu::BvhNode& n = bin[b];
    if (n.count > 0) {
      first[b] = n.child_or_first;
      count[b] = n.count;
      return true;
    }
    std::uint32_t l = n.child_or_first, r = l + 1;
    bool ok = ranges(l) && ranges(r);
    first[b] = first[l];
    count[b] = count[l] + count[r];
    return ok && first[r] == first[l] + count[l];
  }

  bool is_leaf(std::uint32_t b) const { return bin[b].count > 0 || count[b] <= kMergeLeaf; }

  std::uint32_t leaf_word(std::uint32_t b) {
    std::uint32_t f = bin[b].count > 0 ? bin[b].child_or_first : first[b];
    std::uint32_t c = bin[b].count > 0 ? bin[b].count : count[b];
    std::uint32_t g0 = std::uint32_t(out.groups.size());
    for (std::uint32_t i = 0; i < c; i += 4) {
      Tri4 g{};
      for (std::uint32_t k = 0; k < 4; ++k) {
        bool real = i + k < c;
        const gpu::Triangle& t = tris[f + std::min(i + k, c - 1)];
        g.prim[k] = real ? f + i + k : kNoPrim;
        for (int a = 0; a < 3; ++a) {
          g.v[a][k] = t.v0[a];
          g.v[3 + a][k] = t.v1[a];
          g.v[6 + a][k] = t.v2[a];
        }
      }
      out.groups.push_back(g);
    }
    std::uint32_t ng = std::uint32_t(out.groups.size()) - g0;
    if (g0 > kFirstMask) throw Error("cpu accel", "too many triangle groups for the child encoding");
    return kLeafBit | (ng << kGroupShift) | g0;
  }

  std::uint32_t node(std::uint32_t b) {
    std::uint32_t kids[4] = {bin[b].child_or_first, bin[b].child_or_first + 1, 0, 0};
    std::uint32_t n = 2;
    // Open the largest interior child until four children are reached (SAH-like: the biggest
    // box is the one most rays enter).
    while (n < 4) {
      int best = -1;
      float best_area = -1.0f;
      for (std::uint32_t k = 0; k < n; ++k)
        if (!is_leaf(kids[k]) && area(bin[kids[k]]) > best_area) {
          best = int(k);
          best_area = area(bin[kids[k]]);
        }
      if (best < 0) break;
      std::uint32_t c = bin[kids[best]].child_or_first;
      kids[best] = c;
      kids[n++] = c + 1;
    }
    std::uint32_t me = std::uint32_t(out.nodes.size());
    out.nodes.emplace_back();
    Node4 nd{};
    nd.n = n;
    for (std::uint32_t k = 0; k < 4; ++k) {
      const gpu::BvhNode& c = bin[kids[std::min(k, n - 1)]];
      for (int a = 0; a < 3; ++a) {
        nd.lo[a][k] = c.bmin[a];
        nd.hi[a][k] = c.bmax[a];
      }
    }
    for (std::uint32_t k = 0; k < n; ++k) nd.child[k] = is_leaf(kids[k]) ? leaf_word(kids[k]) : node(kids[k]);
    out.nodes[me] = nd;
    return me;
  }
};

struct Entry {
  std::uint32_t child;
  float tnear;
};

struct RaySse {
  __m128 o[3], inv[3];
};

// intersect_box over four children at once, same operations in the same order.
inline int box4(const Node4& nd, const RaySse& r, float tmax, __m128& tnear) {
  __m128 tn = _mm_setzero_ps();
  __m128 tf = _mm_set1_ps(tmax);
  __m128 tnx, tfx;
  for (int a = 0; a < 3; ++a) {
    __m128 t0 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(nd.lo[a]), r.o[a]), r.inv[a]);
    __m128 t1 = _mm_mul_ps(_mm_sub_ps(_mm_load_ps(nd.hi[a]), r.o[a]), r.inv[a]);
    __m128 mn = _mm_min_ps(t0, t1), mx = _mm_max_ps(t0, t1);
    if (a == 0) {
      tnx = mn;
      tfx = mx;
    } else if (a == 1) {
      tnx = _mm_max_ps(tnx, mn);
      tfx = _mm_min_ps(tfx, mx);
    } else {
      tn = _mm_max_ps(tnx, _mm_max_ps(mn, tn));
      tf = _mm_min_ps(tfx, _mm_min_ps(mx, tf));
    }
  }
  tf = _mm_mul_ps(tf, _mm_set1_ps(gpu::RAIO_SLAB_PAD));
  tnear = tn;
  int mask = _mm_movemask_ps(_mm_cmple_ps(tn, tf));
  return mask & ((1 << nd.n) - 1);
}

RaySse sse_ray(glm::vec3 org, glm::vec3 dir) {
  glm::vec3 inv = gpu::safe_inverse(dir);
  RaySse r;
  for (int a = 0; a < 3; ++a) {
    r.o[a] = _mm_set1_ps(org[a]);
    r.inv[a] = _mm_set1_ps(inv[a]);
  }
  return r;
}

// Visits children nearest first; Leaf(const Tri4* groups, n) returns true to stop the query.
template <class Tmax, class Leaf>
inline void traverse(const CpuAccelData& d, const RaySse& r, Tmax tmax_of, Leaf leaf) {
  Entry stack[4 * gpu::RAIO_BVH_STACK];
  int sp = 0;
  std::uint32_t cur = 0;  // the node being opened
  const Tri4* groups = d.groups.data();
  while (true) {
    const Node4& nd = d.nodes[cur];
    __m128 tnv;
    int mask = box4(nd, r, tmax_of(), tnv);
    alignas(16) float tn[4];
    _mm_store_ps(tn, tnv);
    if (mask != 0) {
      // Sort the hit children by decreasing tnear (at most 4, insertion), push all but the
      // nearest, and take the nearest at once.
      Entry hit[4];
      int m = 0;
      while (mask) {
        int k = __builtin_ctz(unsigned(mask));
        mask &= mask - 1;
        Entry x{nd.child[k], tn[k]};
        int j = m++;
        while (j > 0 && hit[j - 1].tnear < x.tnear) {
          hit[j] = hit[j - 1];
          --j;
        }
        hit[j] = x;
      }
      for (int k = 0; k < m - 1; ++k) stack[sp++] = hit[k];
      std::uint32_t c = hit[m - 1].child;
      if (!(c & kLeafBit)) {
        cur = c;
        continue;
      }
      if (leaf(groups + (c & kFirstMask), (c & ~kLeafBit) >> kGroupShift)) return;
    }
    // Pop the next entry still in reach; leaves are tested right here.
    while (true) {
      if (sp == 0) return;
      Entry e = stack[--sp];
      if (e.tnear > tmax_of() * gpu::RAIO_SLAB_PAD) continue;
      if (!(e.child & kLeafBit)) {
        cur = e.child;
        break;
      }
      if (leaf(groups + (e.child & kFirstMask), (e.child & ~kLeafBit) >> kGroupShift)) return;
    }
  }
}

// list_closest over the leaf's triangles, in their list order.
inline void leaf_closest(const gpu::SceneView& scene, const Tri4* g, std::uint32_t ng, const RayTri4& rt,
                         glm::vec3 org, glm::vec3 dir, gpu::HitItem& hit) {
  for (std::uint32_t j = 0; j < ng; ++j) {
    Tri4Hits h;
    int mask = intersect_tri4(g[j], rt, hit.t * gpu::RAIO_T_MARGIN, h);
    while (mask) {
      int k = __builtin_ctz(unsigned(mask));
      mask &= mask - 1;
      float tmax = hit.t * gpu::RAIO_T_MARGIN;  // lowered by earlier lanes?
      if (h.ts[k] >= tmax * h.ds[k] || !(h.t[k] < tmax)) continue;
      std::uint32_t i = g[j].prim[k];
      if (!gpu::hit_in_box(scene.triangles[i], org, dir, h.t[k])) continue;
      if (!gpu::closer_hit(scene, h.t[k], i, hit)) continue;
      hit.t = h.t[k];
      hit.u = h.u[k];
      hit.v = h.v[k];
      hit.prim = i;
    }
  }
}

// list_any over the leaf's triangles.
inline bool leaf_any(const gpu::SceneView& scene, const Tri4* g, std::uint32_t ng, const RayTri4& rt,
                     glm::vec3 org, glm::vec3 dir, float tmax) {
  for (std::uint32_t j = 0; j < ng; ++j) {
    Tri4Hits h;
    int mask = intersect_tri4(g[j], rt, tmax, h);
    while (mask) {
      int k = __builtin_ctz(unsigned(mask));
      mask &= mask - 1;
      if (gpu::hit_in_box(scene.triangles[g[j].prim[k]], org, dir, h.t[k])) return true;
    }
  }
  return false;
}

}  // namespace

std::size_t CpuAccel::bytes() const {
  return data ? data->nodes.size() * sizeof(Node4) + data->groups.size() * sizeof(Tri4) : 0;
}

CpuAccel build_cpu_accel(const PreparedScene& scene) {
  CpuAccel a;
  // A tree that is one leaf gains nothing from the wide layout: the shared traversal runs it.
  if (!scene.uses_bvh || scene.nodes.empty() || scene.nodes[0].count > 0) return a;
  auto d = std::make_shared<CpuAccelData>();
  Collapser c{scene.nodes, scene.triangles, std::vector<std::uint32_t>(scene.nodes.size()),
              std::vector<std::uint32_t>(scene.nodes.size()), *d};
  if (!c.ranges(0)) std::fill(c.count.begin(), c.count.end(), kMergeLeaf + 1);  // merge nothing
  d->nodes.reserve(scene.nodes.size() / 4 + 1);
  d->groups.reserve(scene.triangles.size() / 2 + 1);
  c.node(0);
  a.data = std::move(d);
  return a;
}

void intersect_batch(const CpuAccel& accel, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  if (!accel.data || (fp.flags & gpu::RAIO_FLAG_USE_BVH) == 0u || (fp.flags & gpu::RAIO_FLAG_MT_EPSILON) != 0u) {
    intersect_batch(scene, fp, rays, hits, n);
    return;
  }
  const CpuAccelData& d = *accel.data;
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::RayItem& ray = rays[i];
    gpu::HitItem hit{ray.tmax, 0.0f, 0.0f, gpu::RAIO_NO_HIT};
    RayTri4 rt = ray_tri4(ray.origin, gpu::watertight_setup(ray.dir));
    RaySse r = sse_ray(ray.origin, ray.dir);
    // The root box is the binary root's, tested as bvh_closest tests it.
    const gpu::BvhNode& root = scene.nodes[0];
    if (gpu::intersect_box(ray.origin, gpu::safe_inverse(ray.dir), root.bmin, root.bmax,
                           hit.t * gpu::RAIO_T_MARGIN) >= 0.0f)
      traverse(
          d, r, [&] { return hit.t * gpu::RAIO_T_MARGIN; },
          [&](const Tri4* g, std::uint32_t ng) {
            leaf_closest(scene, g, ng, rt, ray.origin, ray.dir, hit);
            return false;
          });
    hits[i] = hit;
  }
}

std::size_t occluded_batch(const CpuAccel& accel, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n) {
  if (!accel.data || (fp.flags & gpu::RAIO_FLAG_USE_BVH) == 0u || (fp.flags & gpu::RAIO_FLAG_MT_EPSILON) != 0u)
    return occluded_batch(scene, fp, shadows, occluded, n);
  const CpuAccelData& d = *accel.data;
  std::size_t tested = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::ShadowItem& s = shadows[i];
    occluded[i] = 0;
    if (!(s.tmax > 0.0f)) continue;
    ++tested;
    RayTri4 rt = ray_tri4(s.origin, gpu::watertight_setup(s.dir));
    RaySse r = sse_ray(s.origin, s.dir);
    float tmax = s.tmax * gpu::RAIO_T_MARGIN;
    const gpu::BvhNode& root = scene.nodes[0];
    if (gpu::intersect_box(s.origin, gpu::safe_inverse(s.dir), root.bmin, root.bmax, tmax) < 0.0f) continue;
    traverse(
        d, r, [&] { return tmax; },
        [&](const Tri4* g, std::uint32_t ng) {
          if (!leaf_any(scene, g, ng, rt, s.origin, s.dir, s.tmax)) return false;
          occluded[i] = 1;
          return true;
        });
  }
  return tested;
}

}  // namespace raio::cpu
