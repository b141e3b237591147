#include "frame_plan.h"

#include <string>

#include <glm/glm.hpp>

#include "shared/layout.h"

namespace raio {

RenderGraph build_frame_graph(const FramePlanOptions& o) {
  RenderGraph rg;
  rg.options = o;
  FrameGraph& g = rg.graph;
  const std::size_t n = o.tile_pixels;
  const std::size_t film = o.film_pixels ? o.film_pixels : n;
  rg.film = g.add_buffer({"film", sizeof(glm::vec4), film, Lifetime::persistent, false});

  if (o.kind == FrameKind::fill_x || o.kind == FrameKind::fill_y) {
    bool x = o.kind == FrameKind::fill_x;
    g.add_pass({x ? "fill_x" : "fill_y", "fill", x ? Kernel::fill_x : Kernel::fill_y, {}, {rg.film}});
    g.compile();
    return rg;
  }

  rg.rays[0] = g.add_buffer({"rays.a", sizeof(gpu::RayItem), n, Lifetime::transient, true});
  if (o.kind == FrameKind::ray_direction) {
    g.add_pass({"raygen", "raygen", Kernel::raygen, {}, {rg.rays[0]}});
    g.add_pass({"shade", "shade", Kernel::shade_direction, {rg.rays[0]}, {rg.film}, rg.rays[0]});
    g.compile();
    return rg;
  }

  rg.triangles = g.add_buffer({"triangles", sizeof(gpu::Triangle), o.triangles, Lifetime::persistent, false});
  if (o.bvh) rg.nodes = g.add_buffer({"bvh_nodes", sizeof(gpu::BvhNode), o.nodes, Lifetime::persistent, false});
  if (o.normals)
    rg.normals = g.add_buffer({"normals", sizeof(gpu::TriangleNormals), o.triangles, Lifetime::persistent, false});
  rg.materials = g.add_buffer({"materials", sizeof(gpu::Material), o.materials, Lifetime::persistent, false});
  if (o.light_count > 0)
    rg.lights = g.add_buffer({"lights", sizeof(gpu::Light), o.light_count, Lifetime::persistent, false});
  if (o.aov) rg.aov = g.add_buffer({"aov", sizeof(gpu::AovItem), film, Lifetime::persistent, false});
  if (o.bounces > 0) rg.rays[1] = g.add_buffer({"rays.b", sizeof(gpu::RayItem), n, Lifetime::transient, true});
  rg.hits = g.add_buffer({"hits", sizeof(gpu::HitItem), n, Lifetime::transient, false});
  if (o.light_count > 0)
    rg.shadows = g.add_buffer({"shadows", sizeof(gpu::ShadowItem), n * o.light_count, Lifetime::transient, false});

  // Scene buffers every intersecting pass reads, in binding order.
  std::vector<BufferId> geometry = {rg.triangles};
  if (o.bvh) geometry.push_back(rg.nodes);

  g.add_pass({"raygen", "raygen", Kernel::raygen, {}, {rg.rays[0]}});
  for (std::uint32_t b = 0; b <= o.bounces; ++b) {
    const std::string sfx = "." + std::to_string(b);
    BufferId in = rg.rays[b % 2];
    BufferId out = (b < o.bounces) ? rg.rays[(b + 1) % 2] : kNoBuffer;

    PassDecl isect{"intersect" + sfx, "intersect", Kernel::intersect, geometry, {rg.hits}, in, b};
    isect.reads.push_back(in);
    g.add_pass(isect);

    PassDecl shade{"shade" + sfx, "shade", Kernel::shade, {rg.triangles, rg.materials}, {rg.film}, in, b};
    if (o.normals) shade.reads.push_back(rg.normals);
    if (o.light_count > 0) shade.reads.push_back(rg.lights);
    shade.reads.push_back(in);
    shade.reads.push_back(rg.hits);
    shade.reads.push_back(rg.film);
    if (o.light_count > 0) shade.writes.push_back(rg.shadows);
    if (out != kNoBuffer) shade.writes.push_back(out);
    if (b == 0 && o.aov) shade.writes.push_back(rg.aov);
    g.add_pass(shade);

    if (o.light_count > 0) {
      PassDecl occ{"occlude" + sfx, "occlude", Kernel::occlude, geometry, {rg.film}, in, b};
      occ.reads.push_back(rg.shadows);
      occ.reads.push_back(rg.film);
      g.add_pass(occ);
    }
  }
  g.compile();
  return rg;
}

}  // namespace raio
