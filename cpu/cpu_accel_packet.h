// Packet traversal of the CPU layout: V::W rays at once, one SIMD lane per ray, for coherent
// batches (camera rays, shadow rays towards one light from neighbouring pixels). A node's
// children are tested one by one against all the packet's rays (the same intersect_box
// operations per lane as box_w, with min/max in glm's operand order), a child is entered by the
// lanes whose own test passes, and leaves are run for each entering ray by the single-ray leaf
// kernels of cpu_accel_kernels.h with that ray's own bound. Each ray therefore tests every
// triangle its single-ray traversal would (every child box it reaches, under its own bound)
// and perhaps more, in another order, and the closest hit does not depend on either (smallest
// t, ties to the lowest Triangle.id); any-hit answers "is there a hit within tmax", which no
// order changes. test_bvh checks packets against the shared traversal bit for bit.
#pragma once
#include "cpu_accel_kernels.h"

namespace raio::cpu::kernels {

template <int P>
struct PacketEntry {
  alignas(4 * P) float tn[P];  // entry distance per lane, valid in mask
  std::uint32_t child;
  int mask;
};

// Rays r[0..P) (lanes not in `live` are ignored), per-lane bound tmax[] (updated by the leaf
// callback); Leaf(groups, n, lane) tests one ray and returns true when that lane is finished
// (any-hit); the traversal then drops it.
// Single(lane, node) traverses the subtree at `node` for one lane alone (cheaper than a packet
// of one) and returns true when that lane is finished.
template <class V, class Leaf, class Single>
inline void packet_traverse(const AccelW<V::W>& d, const Ray<V>* r, float* tmax, int live, Leaf leaf,
                            Single single) {
  using R = typename V::R;
  constexpr int W = V::W, P = V::W;
  R o[3], inv[3];
  for (int a = 0; a < 3; ++a) {
    alignas(4 * P) float ov[P], iv[P];
    for (int l = 0; l < P; ++l) {
      ov[l] = r[l].org[a];
      iv[l] = r[l].inv_s[a];
    }
    o[a] = V::load(ov);
    inv[a] = V::load(iv);
  }
  const R pad = V::set1(gpu::RAIO_SLAB_PAD);
  const TriW<W>* groups = d.groups.data();
  const NodeW<W>* nodes = d.nodes.data();
  PacketEntry<P> stack[W * gpu::RAIO_BVH_STACK];
  int sp = 0;
  std::uint32_t cur = 0;
  int mask = live;
  // Runs a leaf for the lanes in m; returns false when no lane is left alive.
  auto run_leaf = [&](std::uint32_t c, int m) {
    const TriW<W>* g = groups + (c & kFirstMask);
    std::uint32_t ng = (c & ~kLeafBit) >> kGroupShift;
    for (; m; m &= m - 1) {
      int l = __builtin_ctz(unsigned(m));
      if (leaf(g, ng, l)) live &= ~(1 << l);
    }
    return live != 0;
  };
  while (true) {
    if ((mask & (mask - 1)) == 0) {
      int l = __builtin_ctz(unsigned(mask));
      if (single(l, cur)) {
        live &= ~(1 << l);
        if (!live) return;
      }
      goto pop;
    }
    {
    const NodeW<W>& nd = nodes[cur];
    R tm = V::load(tmax);
    PacketEntry<P> hit[W + 1];  // one spare: the last child is written even when missed
    int nh = 0;
    for (std::uint32_t k = 0; k < nd.n; ++k) {
      R tn[3], tf[3];
      for (int a = 0; a < 3; ++a) {
        R t0 = V::mul(V::sub(V::set1(nd.lo[a][k]), o[a]), inv[a]);
        R t1 = V::mul(V::sub(V::set1(nd.hi[a][k]), o[a]), inv[a]);
        tn[a] = V::min(t1, t0);
        tf[a] = V::max(t1, t0);
      }
      R tnear = V::max(V::max(V::zero(), tn[2]), V::max(tn[1], tn[0]));
      R tfar = V::mul(V::min(V::min(tm, tf[2]), V::min(tf[1], tf[0])), pad);
      int m = V::movemask(V::cmple(tnear, tfar)) & mask & live;
      // Written whether hit or not, kept by advancing nh: no branch to mispredict per child.
      V::store(hit[nh].tn, tnear);
      hit[nh].child = nd.child[k];
      hit[nh].mask = m;
      nh += m != 0;
    }
    bool descend = false;
    if (nh > 0) {
      // Order by the entry distance of the first lane of each: push farthest first.
      float key[W];
      for (int j = 0; j < nh; ++j) key[j] = hit[j].tn[__builtin_ctz(unsigned(hit[j].mask))];
      int near = 0;
      for (int j = 1; j < nh; ++j)
        if (key[j] < key[near]) near = j;
      // The others in decreasing key (insertion, at most W - 1).
      int base = sp;
      for (int j = 0; j < nh; ++j) {
        if (j == near) continue;
        int q = sp++;
        while (q > base && key[j] > stack[q - 1].tn[__builtin_ctz(unsigned(stack[q - 1].mask))]) {
          stack[q] = stack[q - 1];
          --q;
        }
        stack[q] = hit[j];
      }
      std::uint32_t c = hit[near].child;
      if (!(c & kLeafBit)) {
        cur = c;
        mask = hit[near].mask;
        descend = true;
      } else if (!run_leaf(c, hit[near].mask)) {
        return;
      }
    }
    if (descend) continue;
    }
  pop:
    // Pop the next entry some live lane still reaches; leaves are run right here.
    while (true) {
      if (sp == 0) return;
      const PacketEntry<P>& e = stack[--sp];
      int m = e.mask & live & V::movemask(V::cmple(V::load(e.tn), V::mul(V::load(tmax), pad)));
      if (!m) continue;
      if (!(e.child & kLeafBit)) {
        cur = e.child;
        mask = m;
        break;
      }
      if (!run_leaf(e.child, m)) return;
    }
  }
}

// Whether P consecutive rays are worth a packet: all directions in one octant (their slabs
// then overlap well); others go one by one.
template <int P, class Item>
inline bool coherent(const Item* items) {
  auto signs = [](glm::vec3 d) { return int(d.x < 0.0f) | int(d.y < 0.0f) << 1 | int(d.z < 0.0f) << 2; };
  int s0 = signs(items[0].dir);
  for (int l = 1; l < P; ++l)
    if (signs(items[l].dir) != s0) return false;
  return true;
}

template <class V>
inline void closest_packets(const AccelW<V::W>& d, const gpu::SceneView& scene, const gpu::RayItem* rays,
                            gpu::HitItem* hits, std::size_t n) {
  constexpr int P = V::W;
  std::size_t i = 0;
  for (; i + P <= n; i += P) {
    if (!coherent<P>(rays + i)) {
      closest_batch<V>(d, scene, rays + i, hits + i, P);
      continue;
    }
    Ray<V> r[P];
    gpu::HitItem h[P];
    alignas(4 * P) float tmax[P];
    for (int l = 0; l < P; ++l) {
      const gpu::RayItem& ray = rays[i + l];
      h[l] = gpu::HitItem{ray.tmax, 0.0f, 0.0f, gpu::RAIO_NO_HIT};
      init_ray<V>(r[l], ray.origin, ray.dir);
      tmax[l] = h[l].t * gpu::RAIO_T_MARGIN;
    }
    packet_traverse<V>(d, r, tmax, (1 << P) - 1, [&](const TriW<V::W>* g, std::uint32_t ng, int l) {
          leaf_closest<V>(scene, g, ng, r[l], h[l]);
          tmax[l] = h[l].t * gpu::RAIO_T_MARGIN;
          return false;
        },
        [&](int l, std::uint32_t node) {
          traverse<V>(
              d, r[l], [&] { return h[l].t * gpu::RAIO_T_MARGIN; },
              [&](const TriW<V::W>* g, std::uint32_t ng) {
                leaf_closest<V>(scene, g, ng, r[l], h[l]);
                return false;
              },
              node);
          tmax[l] = h[l].t * gpu::RAIO_T_MARGIN;
          return false;
        });
    for (int l = 0; l < P; ++l) hits[i + l] = h[l];
  }
  closest_batch<V>(d, scene, rays + i, hits + i, n - i);
}

template <class V>
inline void any_packets(const AccelW<V::W>& d, const gpu::SceneView& scene, const gpu::ShadowItem* shadows,
                        std::uint8_t* occluded, std::size_t n) {
  constexpr int P = V::W;
  std::size_t i = 0;
  for (; i + P <= n; i += P) {
    if (!coherent<P>(shadows + i)) {
      any_batch<V>(d, scene, shadows + i, occluded + i, P);
      continue;
    }
    Ray<V> r[P];
    alignas(4 * P) float tmax[P];
    int live = 0;
    for (int l = 0; l < P; ++l) {
      const gpu::ShadowItem& s = shadows[i + l];
      occluded[i + l] = 0;
      init_ray<V>(r[l], s.origin, s.dir);
      tmax[l] = s.tmax * gpu::RAIO_T_MARGIN;
      if (s.tmax > 0.0f) live |= 1 << l;
    }
    if (live)
      packet_traverse<V>(d, r, tmax, live, [&](const TriW<V::W>* g, std::uint32_t ng, int l) {
            if (!leaf_any<V>(scene, g, ng, r[l], shadows[i + l].tmax)) return false;
            occluded[i + l] = 1;
            return true;
          },
          [&](int l, std::uint32_t node) {
            float tm = tmax[l];
            bool hit = traverse<V>(
                d, r[l], [&] { return tm; },
                [&](const TriW<V::W>* g, std::uint32_t ng) {
                  return leaf_any<V>(scene, g, ng, r[l], shadows[i + l].tmax);
                },
                node);
            if (hit) occluded[i + l] = 1;
            return hit;
          });
  }
  any_batch<V>(d, scene, shadows + i, occluded + i, n - i);
}

}  // namespace raio::cpu::kernels
