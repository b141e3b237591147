// The frames Raio renders, as frame graphs: the full chain (raygen, then per mirror bounce the
// queue bookkeeping, intersect, shade and occlude) and the paper's reduced tests (F5/F6 fills,
// F7 ray directions). Every executor runs these graphs; none has a special path for a test.
#pragma once
#include <cstddef>
#include <cstdint>

#include "frame_graph.h"

namespace raio {

enum class FrameKind {
  render,          // F8, F9 and every glTF scene
  fill_x,          // F5
  fill_y,          // F6
  ray_direction,   // F7
};

struct FramePlanOptions {
  FrameKind kind = FrameKind::render;
  std::size_t tile_pixels = 0;  // the largest tile a device runs: capacity of the wavefront queues
  std::size_t film_pixels = 0;  // pixels of the frame's region: film and AOV (0: tile_pixels)
  std::uint32_t light_count = 0;
  std::uint32_t bounces = 0;  // mirror bounces after the camera ray; 0 when nothing reflects
  bool aov = false;
  bool bvh = false;
  bool normals = false;
  std::size_t triangles = 0;
  std::size_t nodes = 0;
  std::size_t materials = 0;
  // Shading inputs (textures, vertex colours, cut-outs): read by shade, and by intersect and
  // occlude when hit_filter (alpha-tested triangles).
  std::size_t texel_words = 0;        // texel pool, 32-bit words (0: none)
  std::size_t texture_refs = 0;
  std::size_t shading_materials = 0;  // 0: no per-triangle uvs/colours/tangents either
  bool colors = false, tangents = false, hit_filter = false;
};

struct RenderGraph {
  FrameGraph graph;
  FramePlanOptions options;
};

// Builds and compiles the graph. Throws Error("--depth") past the tracked bounces.
RenderGraph build_frame_graph(const FramePlanOptions& options);

}  // namespace raio
