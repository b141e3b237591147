#version 460
#extension GL_GOOGLE_include_directive : require
// raygen: one camera ray per tile pixel into the bounce-0 queue (rays_in of bounce 0).
#include "bindings.glsl"
#include "shared/stages.h"

// Slot row pair s -> row pair of the tile. Where the device profile says a dispatch is split
// into T contiguous ranges of workgroups, one per thread (lavapipe; SPEC_DISPATCH_RANGES = T),
// in row order a thread would get one band of the tile (the sky, say) and another the costly
// band, and the first to finish would idle. So the first
// T * (R / T) row pairs (R / T is PassParams.range_row_pairs) are dealt round-robin: the
// k-th T-th of the slots holds rows k, k + T, k + 2T, ..., every band of the tile. A
// bijection of [0, R): the R % T last rows stay. The passes after raygen consume the queue in
// slot order, so they are balanced too.
uint deal_rows(uint s, uint per, uint ranges) {
  uvec2 kj = exact_divmod(s, max(per, 1u));
  return (s < per * ranges) ? kj.y * ranges + kj.x : s;
}

// Queue slot -> tile-local index. lavapipe runs 8 consecutive slots as one SIMD group and a
// traversal step costs what its slowest lane needs, so the 8 rays of a group should be
// neighbours: slots go to 4x2 pixel blocks when the tile is whole pairs of rows of a width
// divisible by 4, else in pixel order. Only the order changes: every pixel still gets its
// one ray, with the values raygen_item gives it, and its film and AOV entries are addressed
// by the ray's film index.
uint block_order(FrameParams f, uint i) {
  uint tw = f.tile_width != 0u ? f.tile_width : f.width;
  uint pair = 2u * tw;
  // exact_divmod rather than / and %: lavapipe scalarizes an integer division into eight.
  if (tw % 4u != 0u || exact_divmod(f.tile_pixels, pair).y != 0u) return i;
  uvec2 rp = exact_divmod(i, pair);
  uint row_pair = deal_rows(rp.x, u_pass.range_row_pairs, SPEC_DISPATCH_RANGES);
  uint in_pair = rp.y;
  uint block = in_pair >> 3u;
  uint k = in_pair & 7u;
  return (2u * row_pair + (k >> 2u)) * tw + 4u * block + (k & 3u);
}

void main() {
  load_uniforms();
  FrameParams f = frame_params();
  uint i = gl_GlobalInvocationID.x;
  if (i >= f.tile_pixels) return;
  // Two of RayItem's three words: a camera ray's throughput and depth are raygen_item's
  // constants, which shade substitutes at bounce 0 (store_camera_ray in bindings.glsl).
  store_camera_ray(i, raygen_item(f, u_camera, block_order(f, i)));
}
