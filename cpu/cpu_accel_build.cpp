// Builds the CPU layout (cpu_accel_layout.h) from the binary BVH: W-wide nodes made by opening
// the largest interior child until W children are reached (the biggest box is the one most
// rays enter), and leaves copied into SoA triangle groups of W (with their triangles' hit-filter
// bits beside them). A serial walk decides the shape (which binary nodes become wide nodes and
// leaves, in depth-first order); the boxes and the triangle copies, most of the work, are then
// filled in parallel.
#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "cpu_accel_layout.h"
#include "engine/error.h"

namespace raio::cpu {
namespace {

float area(const gpu::BvhNode& n) {
  glm::vec3 d = n.bmax - n.bmin;
  return d.x * d.y + d.y * d.z + d.z * d.x;
}

template <int W>
struct Collapser {
  const std::vector<gpu::BvhNode>& bin;
  const std::vector<gpu::Triangle>& tris;
  std::uint32_t merge_leaf;  // a subtree of at most this many triangles becomes one leaf
  AccelW<W>& out;
  std::vector<std::uint32_t> first, count;  // per binary node: its subtree's triangle range

  // The wide tree's shape, decided by a serial walk that touches binary nodes only: per wide
  // node its binary children and their child words; per leaf its triangle range and groups.
  struct Plan {
    std::uint32_t kids[W];
    std::uint32_t n;
  };
  struct LeafPlan {
    std::uint32_t first, count, group;
  };
  std::vector<Plan> plans;
  std::vector<LeafPlan> leaves;
  std::uint32_t groups = 0;

  // Triangle ranges of every subtree (a subtree's leaves are contiguous: the builder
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

  bool is_leaf(std::uint32_t b) const { return bin[b].count > 0 || count[b] <= merge_leaf; }

  std::uint32_t leaf_word(std::uint32_t b) {
    std::uint32_t g0 = groups, ng = (count[b] + W - 1) / W;
    if (g0 > kFirstMask || ng >= (1u << (31 - kGroupShift)))
      throw Error("cpu accel", "scene too large for the leaf encoding");
    leaves.push_back(LeafPlan{first[b], count[b], g0});
    groups += ng;
    return kLeafBit | (ng << kGroupShift) | g0;
  }

  // Wide node of binary node b, its index in depth-first preorder; child words in `out`.
  std::uint32_t node(std::uint32_t b) {
    Plan pl;
    pl.kids[0] = bin[b].child_or_first;
    pl.kids[1] = bin[b].child_or_first + 1;
    std::uint32_t n = 2;
    while (n < W) {
      int best = -1;
      float best_area = -1.0f;
      for (std::uint32_t k = 0; k < n; ++k)
        if (!is_leaf(pl.kids[k]) && area(bin[pl.kids[k]]) > best_area) {
          best = int(k);
          best_area = area(bin[pl.kids[k]]);
        }
      if (best < 0) break;
      std::uint32_t c = bin[pl.kids[best]].child_or_first;
      pl.kids[best] = c;
      pl.kids[n++] = c + 1;
    }
    pl.n = n;
    std::uint32_t me = std::uint32_t(plans.size());
    plans.push_back(pl);
    out.nodes.emplace_back();
    for (std::uint32_t k = 0; k < n; ++k)
      out.nodes[me].child[k] = is_leaf(pl.kids[k]) ? leaf_word(pl.kids[k]) : node(pl.kids[k]);
    return me;
  }

  // Fills the nodes' boxes and the leaves' triangle groups, in parallel: every slot's place was
  // fixed by the walk, so the layout is the serial one for any thread count.
  void fill(bool filtered) {
    out.groups.resize(groups);
    if (filtered) out.filters.assign(groups, GroupFilter{});
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, plans.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const Plan& pl = plans[i];
        NodeW<W>& nd = out.nodes[i];
        nd.n = pl.n;
        for (std::uint32_t k = 0; k < W; ++k) {
          const gpu::BvhNode& c = bin[pl.kids[std::min(k, pl.n - 1)]];
          for (int a = 0; a < 3; ++a) {
            nd.lo[a][k] = c.bmin[a];
            nd.hi[a][k] = c.bmax[a];
          }
        }
        for (std::uint32_t k = pl.n; k < W; ++k) nd.child[k] = 0;
      }
    });
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 512), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const LeafPlan& lp = leaves[i];
        for (std::uint32_t j = 0; j < lp.count; j += W) {
          TriW<W>& g = out.groups[lp.group + j / W];
          for (std::uint32_t k = 0; k < W; ++k) {
            const gpu::Triangle& t = tris[lp.first + std::min(j + k, lp.count - 1)];
            g.prim[k] = j + k < lp.count ? lp.first + j + k : kNoPrim;
            if (filtered && j + k < lp.count) {
              GroupFilter& f = out.filters[lp.group + j / W];
              if (t.flags & gpu::RAIO_TRI_CULL_BACK) f.cull |= std::uint8_t(1u << k);
              if (t.flags & gpu::RAIO_TRI_ALPHA_MASK) f.alpha |= std::uint8_t(1u << k);
            }
            for (int a = 0; a < 3; ++a) {
              g.v[a][k] = t.v0[a];
              g.v[3 + a][k] = t.v1[a];
              g.v[6 + a][k] = t.v2[a];
            }
          }
        }
      }
    });
  }
};

template <int W>
void collapse(const PreparedScene& scene, std::uint32_t merge_leaf, AccelW<W>& out) {
  std::size_t nb = scene.nodes.size();
  Collapser<W> c{scene.nodes, scene.triangles, merge_leaf, out, std::vector<std::uint32_t>(nb),
                 std::vector<std::uint32_t>(nb), {}, {}, 0};
  if (!c.ranges(0)) c.merge_leaf = 0;
  out.nodes.reserve(nb / W + 1);
  c.plans.reserve(nb / W + 1);
  c.leaves.reserve(nb / 2 + 1);
  c.node(0);
  const bool filtered = std::any_of(scene.triangles.begin(), scene.triangles.end(), [](const gpu::Triangle& t) {
    return (t.flags & (gpu::RAIO_TRI_CULL_BACK | gpu::RAIO_TRI_ALPHA_MASK)) != 0u;
  });
  c.fill(filtered);
}

}  // namespace

std::size_t CpuAccel::bytes() const {
  if (!data) return 0;
  return data->a4.nodes.size() * sizeof(NodeW<4>) + data->a4.groups.size() * sizeof(TriW<4>) +
         data->a8.nodes.size() * sizeof(NodeW<8>) + data->a8.groups.size() * sizeof(TriW<8>) +
         (data->a4.filters.size() + data->a8.filters.size()) * sizeof(GroupFilter);
}

int CpuAccel::width() const { return data ? data->width : 0; }

bool cpu_has_avx2() { return __builtin_cpu_supports("avx2"); }
bool cpu_has_avx512() { return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx2"); }

CpuAccel build_cpu_accel(const PreparedScene& scene, int width) {
  CpuAccel a;
  // A tree that is one leaf gains nothing from the wide layout: the shared traversal runs it.
  if (!scene.uses_bvh || scene.nodes.empty() || scene.nodes[0].count > 0) return a;
  if (width == 0) width = cpu_has_avx512() ? 16 : cpu_has_avx2() ? 8 : 4;
  if (width != 4 && !(width == 8 && cpu_has_avx2()) && !(width == 16 && cpu_has_avx512()))
    throw Error("cpu accel", "width " + std::to_string(width) + " is not available on this CPU");
  auto d = std::make_shared<CpuAccelData>();
  d->width = width;
  // Leaves of up to 8 triangles: one SIMD test (docs/bvh.md has the measurement).
  if (width >= 8)
    collapse(scene, 8, d->a8);
  else
    collapse(scene, 8, d->a4);
  a.data = std::move(d);
  return a;
}

}  // namespace raio::cpu
