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
  rg.film = g.add_buffer({"film", sizeof(glm::vec4), n, Lifetime::persistent, false});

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
  if (o.aov) rg.aov = g.add_buffer({"aov", sizeof(gpu::AovItem), n, Lifetime::persistent, false});
  if (o.bounces > 0) rg.rays[1] = g.add_buffer({"rays.b", sizeof(gpu::RayItem), n, Lifetime::transient, true});
  rg.hits = g.add_buffer({"hits", sizeof(gpu::HitItem), n, Lifetime::transient, false});
  if (o.light_count > 0)
    rg.shadows = g.add_buffer({"shadows", sizeof(gpu::ShadowItem), n * o.light_count, Lifetime::transient, false});

  // Scene buffers every intersecting pass reads, in binding order.
  std::vector<BufferId> geometry = {rg.triangles};
  if (o.bvh) geometry.push_back(rg.nodes);

  // Textures and the per-triangle inputs of materials that vary: what shade reads besides the
  // material table, and what an alpha test in intersect/occlude reads too.
  std::vector<BufferId> inputs;
  auto scene_buffer = [&](const char* name, std::size_t bytes, std::size_t count) {
    const BufferId id = g.add_buffer({name, bytes, count, Lifetime::persistent, false});
    inputs.push_back(id);
    return id;
  };
  if (o.texel_words > 0) rg.texel_pool = scene_buffer("texel_pool", 4, o.texel_words);
  if (o.texture_refs > 0) rg.texture_refs = scene_buffer("texture_refs", sizeof(gpu::TextureRef), o.texture_refs);
  if (o.shading_materials > 0) {
    rg.shading_materials = scene_buffer("shading_materials", sizeof(gpu::ShadingMaterial), o.shading_materials);
    rg.uvs = scene_buffer("uvs", sizeof(gpu::TriangleUVs), o.triangles);
    if (o.colors) rg.colors = scene_buffer("colors", sizeof(gpu::TriangleColors), o.triangles);
    if (o.tangents) rg.tangents = scene_buffer("tangents", sizeof(gpu::TriangleTangents), o.triangles);
  }
  if (o.hit_filter) geometry.insert(geometry.end(), inputs.begin(), inputs.end());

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
    shade.reads.insert(shade.reads.end(), inputs.begin(), inputs.end());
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
