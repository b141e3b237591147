#include "frame_plan.h"

#include <string>

#include <glm/glm.hpp>

#include "error.h"
#include "shared/bindings.h"
#include "shared/layout.h"

namespace raio {

using namespace gpu;

RenderGraph build_frame_graph(const FramePlanOptions& o) {
  RenderGraph rg;
  rg.options = o;
  FrameGraph& g = rg.graph;
  const std::size_t n = o.tile_pixels;
  const std::size_t film_pixels = o.film_pixels ? o.film_pixels : n;
  const BufferId film = g.add_buffer({"film", sizeof(glm::vec4), film_pixels, Lifetime::persistent});
  const Use film_rw{film, Access::read_write, RAIO_BIND_FILM};

  if (o.kind == FrameKind::fill_x || o.kind == FrameKind::fill_y) {
    const bool x = o.kind == FrameKind::fill_x;
    g.add_pass({x ? "fill_x" : "fill_y", "fill", x ? Kernel::fill_x : Kernel::fill_y, {film_rw}});
    g.compile();
    return rg;
  }

  auto queue = [&](const char* name, std::size_t element, std::size_t per_pixel) {
    BufferDecl d{name, element, per_pixel * n};
    d.per_pixel = per_pixel;
    return g.add_buffer(d);
  };
  const BufferId rays_a = queue("rays.a", sizeof(RayItem), 1);
  if (o.kind == FrameKind::ray_direction) {
    g.add_pass({"raygen", "raygen", Kernel::raygen, {{rays_a, Access::write, RAIO_BIND_RAYS_IN}}});
    g.add_pass({"shade", "shade", Kernel::shade_direction, {{rays_a, Access::read, RAIO_BIND_RAYS_IN}, film_rw}});
    g.compile();
    return rg;
  }

  if (o.bounces > RAIO_MAX_DEPTH)
    throw Error("--depth", std::to_string(o.bounces) + " is out of range (0.." + std::to_string(RAIO_MAX_DEPTH) + ")");
  const BufferId triangles = g.add_buffer({"triangles", sizeof(Triangle), o.triangles, Lifetime::persistent});
  const BufferId nodes =
      o.bvh ? g.add_buffer({"bvh_nodes", sizeof(BvhNode), o.nodes, Lifetime::persistent}) : kNoBuffer;
  const BufferId normals =
      o.normals ? g.add_buffer({"normals", sizeof(TriangleNormals), o.triangles, Lifetime::persistent}) : kNoBuffer;
  const BufferId materials = g.add_buffer({"materials", sizeof(Material), o.materials, Lifetime::persistent});
  const BufferId lights =
      o.light_count > 0 ? g.add_buffer({"lights", sizeof(Light), o.light_count, Lifetime::persistent}) : kNoBuffer;
  const BufferId aov = o.aov ? g.add_buffer({"aov", sizeof(AovItem), film_pixels, Lifetime::persistent}) : kNoBuffer;
  const BufferId rays_b = o.bounces > 0 ? queue("rays.b", sizeof(RayItem), 1) : kNoBuffer;
  const BufferId hits = queue("hits", sizeof(HitItem), 1);
  const BufferId shadows = o.light_count > 0 ? queue("shadows", sizeof(ShadowItem), o.light_count) : kNoBuffer;
  // Queue counts and the tile's totals, and the dispatch arguments of every bounce after the
  // camera rays: written on the device by the bookkeeping pass, never read by the host
  // between stages.
  BufferDecl counters_decl{"counters", sizeof(std::uint32_t), RAIO_COUNTER_WORDS};
  counters_decl.zeroed = true;
  const BufferId counters = g.add_buffer(counters_decl);
  const BufferId dispatch = g.add_buffer({"dispatch", 3 * sizeof(std::uint32_t), o.bounces + 1});

  std::vector<Use> geometry = {{triangles, Access::read, RAIO_BIND_TRIANGLES}};
  if (o.bvh) geometry.push_back({nodes, Access::read, RAIO_BIND_NODES});

  // Textures and the per-triangle inputs of materials that vary: what shade reads besides the
  // material table, and what an alpha test in intersect/occlude reads too. Each is read at its
  // own texel binding (kernels/shared/bindings.h).
  std::vector<Use> inputs;
  auto scene_buffer = [&](const char* name, std::size_t bytes, std::size_t count, std::uint32_t binding) {
    const BufferId id = g.add_buffer({name, bytes, count, Lifetime::persistent});
    inputs.push_back({id, Access::read, binding});
  };
  if (o.texel_words > 0) scene_buffer("texel_pool", 4, o.texel_words, RAIO_BIND_TEXEL_POOL);
  if (o.texture_refs > 0) scene_buffer("texture_refs", sizeof(TextureRef), o.texture_refs, RAIO_BIND_TEXTURE_REFS);
  if (o.shading_materials > 0) {
    scene_buffer("shading_materials", sizeof(ShadingMaterial), o.shading_materials, RAIO_BIND_SHADING_MATERIALS);
    scene_buffer("uvs", sizeof(TriangleUVs), o.triangles, RAIO_BIND_UVS);
    if (o.colors) scene_buffer("colors", sizeof(TriangleColors), o.triangles, RAIO_BIND_COLORS);
    if (o.tangents) scene_buffer("tangents", sizeof(TriangleTangents), o.triangles, RAIO_BIND_TANGENTS);
  }
  if (o.hit_filter) geometry.insert(geometry.end(), inputs.begin(), inputs.end());

  g.add_pass({"raygen", "raygen", Kernel::raygen, {{rays_a, Access::write, RAIO_BIND_RAYS_IN}}});
  for (std::uint32_t b = 0; b <= o.bounces; ++b) {
    const std::string sfx = "." + std::to_string(b);
    const BufferId in = (b % 2) ? rays_b : rays_a;
    const BufferId out = b < o.bounces ? ((b % 2) ? rays_a : rays_b) : kNoBuffer;
    // Bounce 0 runs one item per tile pixel; later bounces as many as the last shade appended.
    const Dispatch dispatch_kind = b == 0 ? Dispatch::tile_pixels : Dispatch::indirect;
    auto counted = [&](PassDecl p) {
      if (b > 0) p.uses.push_back({dispatch, Access::indirect, RAIO_BIND_DISPATCH});
      p.dispatch = dispatch_kind;
      p.bounce = b;
      return p;
    };

    PassDecl args{"queue_args" + sfx, "", Kernel::queue_args,
                  {{counters, Access::read_write, RAIO_BIND_COUNTERS}, {dispatch, Access::write, RAIO_BIND_DISPATCH}}};
    args.dispatch = Dispatch::single;
    args.bounce = b;
    g.add_pass(args);

    PassDecl isect{"intersect" + sfx, "intersect", Kernel::intersect, geometry};
    isect.uses.push_back({in, Access::read, RAIO_BIND_RAYS_IN});
    isect.uses.push_back({counters, Access::read, RAIO_BIND_COUNTERS});
    isect.uses.push_back({hits, Access::write, RAIO_BIND_HITS});
    isect.items_word = std::int32_t(RAIO_COUNTER_RAY_TOTAL + b);
    g.add_pass(counted(isect));

    PassDecl shade{"shade" + sfx, "shade", Kernel::shade,
                   {{triangles, Access::read, RAIO_BIND_TRIANGLES}, {materials, Access::read, RAIO_BIND_MATERIALS}}};
    if (o.normals) shade.uses.push_back({normals, Access::read, RAIO_BIND_NORMALS});
    shade.uses.insert(shade.uses.end(), inputs.begin(), inputs.end());
    if (o.light_count > 0) shade.uses.push_back({lights, Access::read, RAIO_BIND_LIGHTS});
    shade.uses.push_back({in, Access::read, RAIO_BIND_RAYS_IN});
    shade.uses.push_back({hits, Access::read, RAIO_BIND_HITS});
    shade.uses.push_back(film_rw);
    // Mirror rays are appended to the next queue through its count.
    shade.uses.push_back({counters, out != kNoBuffer ? Access::append : Access::read, RAIO_BIND_COUNTERS});
    if (o.light_count > 0) shade.uses.push_back({shadows, Access::write, RAIO_BIND_SHADOWS});
    if (out != kNoBuffer) shade.uses.push_back({out, Access::write, RAIO_BIND_RAYS_OUT});
    // Every bounce adds to the AOV sums: mirror rays carry their pixel's albedo and normal on.
    if (o.aov) shade.uses.push_back({aov, Access::read_write, RAIO_BIND_AOV});
    shade.items_word = std::int32_t(RAIO_COUNTER_RAY_TOTAL + b);
    g.add_pass(counted(shade));

    if (o.light_count > 0) {
      PassDecl occ{"occlude" + sfx, "occlude", Kernel::occlude, geometry};
      occ.uses.push_back({in, Access::read, RAIO_BIND_RAYS_IN});
      occ.uses.push_back({shadows, Access::read, RAIO_BIND_SHADOWS});
      occ.uses.push_back(film_rw);
      occ.uses.push_back({counters, Access::append, RAIO_BIND_COUNTERS});  // the shadow rays it tested
      occ.items_word = std::int32_t(RAIO_COUNTER_SHADOW_TOTAL + b);
      g.add_pass(counted(occ));
    }
  }
  g.compile();
  return rg;
}

}  // namespace raio
