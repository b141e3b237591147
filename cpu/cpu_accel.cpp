// CPU-only layout: the binary BVH collapsed into 4-wide nodes (children's boxes in SoA, one SSE
// slab test for all four; SSE2 is baseline x86-64, so no run-time dispatch is needed), traversed
// nearest-child first. Leaves are the binary BVH's leaves and their triangles are tested by the
// shared list_closest/list_any, so hits are bit-identical to the shared traversal:
// - the box test repeats intersect_box's exact operations (subtract, multiply, min/max, pad),
//   and every wide child box is a binary node box, so the monotonicity argument of
//   traverse.h (hit_in_box) still guarantees that no accepted hit is culled;
// - a popped entry is skipped iff tnear > (hit.t * margin) * pad, which is exactly when the
//   shared re-test on pop would fail (min and the rounded product commute).
#include <emmintrin.h>


#include "cpu_intersect.h"
#include "kernels/shared/traverse.h"

namespace raio::cpu {

struct alignas(64) Node4 {
  float lo[3][4];
  float hi[3][4];
  std::uint32_t ref[4];    // interior: Node4 index; leaf: first triangle
  std::uint32_t count[4];  // 0 = interior child; else triangles in the leaf
  std::uint32_t n;         // children in use (2..4; 1 only for a single-leaf root)
};

struct CpuAccelData {
  std::vector<Node4> nodes;
  std::uint32_t root_leaf_first = 0, root_leaf_count = 0;  // the whole tree is one leaf
};

namespace {

float area(const gpu::BvhNode& n) {
  glm::vec3 d = n.bmax - n.bmin;
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

std::uint32_t collapse(const std::vector<gpu::BvhNode>& bin, std::uint32_t b, std::vector<Node4>& out) {
  std::uint32_t kids[4] = {bin[b].child_or_first, bin[b].child_or_first + 1, 0, 0};
  std::uint32_t n = 2;
  while (n < 4) {
    int best = -1;
    float best_area = -1.0f;
    for (std::uint32_t k = 0; k < n; ++k)
      if (bin[kids[k]].count == 0 && area(bin[kids[k]]) > best_area) {
        best = int(k);
        best_area = area(bin[kids[k]]);
      }
    if (best < 0) break;
    std::uint32_t c = bin[kids[best]].child_or_first;
    kids[best] = c;
    kids[n++] = c + 1;
  }
  std::uint32_t me = std::uint32_t(out.size());
  out.emplace_back();
  Node4 node{};
  node.n = n;
  for (std::uint32_t k = 0; k < 4; ++k) {
    const gpu::BvhNode& c = bin[kids[std::min(k, n - 1)]];
    for (int a = 0; a < 3; ++a) {
      node.lo[a][k] = c.bmin[a];
      node.hi[a][k] = c.bmax[a];
    }
  }
  for (std::uint32_t k = 0; k < n; ++k) {
    const gpu::BvhNode& c = bin[kids[k]];
    node.count[k] = c.count;
    node.ref[k] = c.count > 0 ? c.child_or_first : collapse(bin, kids[k], out);
  }
  out[me] = node;
  return me;
}

struct Entry {
  std::uint32_t ref, count;
  float tnear;
};

struct RaySse {
  __m128 o[3], inv[3];
};

// intersect_box over four children at once, same operations in the same order.
inline int box4(const Node4& nd, const RaySse& r, float tmax, float tnear_out[4]) {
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
  _mm_storeu_ps(tnear_out, tn);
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

// Visits children nearest first; Leaf(first, count) returns true to stop the query.
template <class Tmax, class Leaf>
void traverse(const CpuAccelData& d, const RaySse& r, Tmax tmax_of, Leaf leaf) {
  Entry stack[4 * gpu::RAIO_BVH_STACK];
  int sp = 0;
  stack[sp++] = {0, 0, 0.0f};
  while (sp > 0) {
    Entry e = stack[--sp];
    float tmax = tmax_of();
    if (e.tnear > tmax * gpu::RAIO_SLAB_PAD) continue;
    if (e.count > 0) {
      if (leaf(e.ref, e.count)) return;
      continue;
    }
    // Descend without touching the stack while a node has children to visit: the nearest is
    // taken at once, the others pushed farthest first.
    while (true) {
      const Node4& nd = d.nodes[e.ref];
      float tn[4];
      int mask = box4(nd, r, tmax, tn);
      if (mask == 0) break;
      Entry hit[4];
      int m = 0;
      while (mask) {
        int k = __builtin_ctz(unsigned(mask));
        mask &= mask - 1;
        // Insertion by decreasing tnear (at most 4 entries).
        Entry x{nd.ref[k], nd.count[k], tn[k]};
        int j = m++;
        while (j > 0 && hit[j - 1].tnear < x.tnear) {
          hit[j] = hit[j - 1];
          --j;
        }
        hit[j] = x;
      }
      for (int k = 0; k < m - 1; ++k) stack[sp++] = hit[k];
      e = hit[m - 1];
      if (e.count > 0) {
        if (leaf(e.ref, e.count)) return;
        break;
      }
      tmax = tmax_of();
    }
  }
}

}  // namespace

std::size_t CpuAccel::bytes() const { return data ? data->nodes.size() * sizeof(Node4) : 0; }

CpuAccel build_cpu_accel(const PreparedScene& scene) {
  CpuAccel a;
  if (!scene.uses_bvh || scene.nodes.empty()) return a;
  auto d = std::make_shared<CpuAccelData>();
  if (scene.nodes[0].count > 0) {
    d->root_leaf_first = scene.nodes[0].child_or_first;
    d->root_leaf_count = scene.nodes[0].count;
  } else {
    collapse(scene.nodes, 0, d->nodes);
  }
  a.data = std::move(d);
  return a;
}

void intersect_batch(const CpuAccel& accel, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                     const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  if (!accel.data || accel.data->nodes.empty() || (fp.flags & gpu::RAIO_FLAG_USE_BVH) == 0u) {
    intersect_batch(scene, fp, rays, hits, n);
    return;
  }
  const CpuAccelData& d = *accel.data;
  bool mt = (fp.flags & gpu::RAIO_FLAG_MT_EPSILON) != 0u;
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::RayItem& ray = rays[i];
    gpu::HitItem hit{ray.tmax, 0.0f, 0.0f, gpu::RAIO_NO_HIT};
    gpu::WatertightRay wr = gpu::watertight_setup(ray.dir);
    RaySse r = sse_ray(ray.origin, ray.dir);
    traverse(
        d, r, [&] { return hit.t * gpu::RAIO_T_MARGIN; },
        [&](std::uint32_t first, std::uint32_t count) {
          gpu::list_closest(scene, first, count, ray.origin, ray.dir, wr, mt, hit);
          return false;
        });
    hits[i] = hit;
  }
}

std::size_t occluded_batch(const CpuAccel& accel, const gpu::SceneView& scene, const gpu::FrameParams& fp,
                           const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n) {
  if (!accel.data || accel.data->nodes.empty() || (fp.flags & gpu::RAIO_FLAG_USE_BVH) == 0u)
    return occluded_batch(scene, fp, shadows, occluded, n);
  const CpuAccelData& d = *accel.data;
  bool mt = (fp.flags & gpu::RAIO_FLAG_MT_EPSILON) != 0u;
  std::size_t tested = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const gpu::ShadowItem& s = shadows[i];
    occluded[i] = 0;
    if (!(s.tmax > 0.0f)) continue;
    ++tested;
    gpu::WatertightRay wr = gpu::watertight_setup(s.dir);
    RaySse r = sse_ray(s.origin, s.dir);
    float tmax = s.tmax * gpu::RAIO_T_MARGIN;
    traverse(
        d, r, [&] { return tmax; },
        [&](std::uint32_t first, std::uint32_t count) {
          if (!gpu::list_any(scene, first, count, s.origin, s.dir, wr, mt, s.tmax)) return false;
          occluded[i] = 1;
          return true;
        });
  }
  return tested;
}

}  // namespace raio::cpu
