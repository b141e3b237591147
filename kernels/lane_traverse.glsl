// BVH traversal shaped for lavapipe's execution model. lavapipe runs a shader as 8-wide SIMD
// code under execution masks: both sides of every `if` execute whatever the lanes chose and a
// loop runs until its last lane leaves, so the cost of one traversal step is every instruction
// in the loop body, on every step. The shared traversal (shared/traverse.h) fetches a node,
// then both children, and fetches a node again to re-test it when popped; here a step fetches
// only the two children (siblings are adjacent, so four consecutive texels), a popped entry is
// re-tested from the entry distance kept on the stack, the per-triangle box check reuses the
// ray's inverse direction, and the closest hit's Triangle.id is kept rather than fetched.
//
// The results are the shared traversal's, bit for bit: every test is made with the same
// functions and operands (intersect_watertight / intersect_mt_epsilon, intersect_box's
// answers from intersect_box_signs with safe_inverse(dir), the same tmax * RAIO_T_MARGIN
// bounds and the same tie rule), and the
// closest hit does not depend on the order triangles are tested in (see shared/traverse.h).
// Needs RAIO_NODE / RAIO_TRIANGLE from bindings.glsl and shared/stages.h included before.
// (A packet variant that walks one node sequence per subgroup was measured: slower, since
// lavapipe's votes are per-lane loops and a texel fetch costs the same at one address.)

// The shared intersect_one with safe_inverse(dir) passed in: the same values, three
// divisions fewer per test.
bool lane_intersect_one(Triangle tri, WatertightRay wr, vec3 org, vec3 dir, vec3 inv, bvec3 neg, float tmax,
                        bool mt, out vec3 tuv) {
  bool hit = mt ? intersect_mt_epsilon(org, dir, tri.v0, tri.v1, tri.v2, tmax, tuv)
                : intersect_watertight(wr, org, tri.v0, tri.v1, tri.v2, tmax, tuv);
  vec3 lo = min(min(tri.v0, tri.v1), tri.v2);
  vec3 hi = max(max(tri.v0, tri.v1), tri.v2);
  return hit && intersect_box_signs(org, inv, neg, lo, hi, tuv.x * RAIO_T_MARGIN) >= 0.0;
}

// The stack, one entry per level at most (the builder bounds depth by 60). An entry is a node
// reference as its parent stores it, child_or_first << 8 | count (the host checks that every
// count is below 256 and every index below 2^24), and the entry distance of its box.
// Globals, not locals passed inout: glslang copies inout arrays in and out at every call.
uint lane_stack_ref[RAIO_BVH_STACK];
float lane_stack_tnear[RAIO_BVH_STACK];

// One step at an interior node whose children are (ref, ref + 1): go to the child the ray
// enters (both: the nearer, the other pushed). False: neither, pop.
bool lane_descend(inout int sp, inout uint ref, inout uint count, vec3 org, vec3 inv, bvec3 neg, float bound) {
  BvhNode l = RAIO_NODE(ref);
  BvhNode r = RAIO_NODE(ref + 1u);
  float tl = intersect_box_signs(org, inv, neg, l.bmin, l.bmax, bound);
  float tr = intersect_box_signs(org, inv, neg, r.bmin, r.bmax, bound);
  bool near_l = tl >= 0.0 && (tr < 0.0 || tl <= tr);
  // Written whether or not both children are hit (the slot above the top is free): a store
  // under the loop's mask alone, not also under the data-dependent "both hit" mask, whose
  // per-lane branches in lavapipe's scatter mispredict.
  lane_stack_ref[sp + 1] = near_l ? (r.child_or_first << 8u) | r.count : (l.child_or_first << 8u) | l.count;
  lane_stack_tnear[sp + 1] = near_l ? tr : tl;
  sp += (tl >= 0.0 && tr >= 0.0) ? 1 : 0;
  ref = near_l ? l.child_or_first : r.child_or_first;
  count = near_l ? l.count : r.count;
  return tl >= 0.0 || tr >= 0.0;
}

// Pops the next entry still within the bound. Its box's exit distance was within the bound
// when pushed and the bound only shrinks, so comparing the entry distance alone gives what
// testing the box again would (min commutes with the rounded scaling by RAIO_SLAB_PAD).
// Closest-hit entries sit at 1..sp above a sentinel at 0 whose entry distance (-1) passes
// every limit, so the loop that skips culled entries has one load and one compare per entry
// and the reference is loaded once, after it.
bool lane_pop(inout int sp, inout uint ref, inout uint count, float bound) {
  float limit = bound * RAIO_SLAB_PAD;
  int s = sp;
  while (lane_stack_tnear[s] > limit) --s;
  uint packed = lane_stack_ref[s];
  ref = packed >> 8u;
  count = packed & 255u;
  sp = max(s - 1, 0);
  return s > 0;
}

// lane_descend for any-hit: the child the ray enters LATER is taken first (the other pushed).
// A shadow ray starts on a surface, inside the boxes around its origin, whose triangles are
// the ones it leaves from and rarely block it; its blockers lie farther along. Any order gives
// the same answer (any hit in (0, tmax) counts). The bound never shrinks, so every pushed entry
// is still within it when popped (intersect_box's tnear <= min(tfar, bound) * RAIO_SLAB_PAD,
// lane_pop's limit): no entry distance is kept.
bool lane_descend_any(inout int sp, inout uint ref, inout uint count, vec3 org, vec3 inv, bvec3 neg, float bound) {
  BvhNode l = RAIO_NODE(ref);
  BvhNode r = RAIO_NODE(ref + 1u);
  float tl = intersect_box_signs(org, inv, neg, l.bmin, l.bmax, bound);
  float tr = intersect_box_signs(org, inv, neg, r.bmin, r.bmax, bound);
  bool take_l = tl >= 0.0 && (tr < 0.0 || tl > tr);
  lane_stack_ref[sp] = take_l ? (r.child_or_first << 8u) | r.count : (l.child_or_first << 8u) | l.count;  // as in lane_descend
  sp += (tl >= 0.0 && tr >= 0.0) ? 1 : 0;
  ref = take_l ? l.child_or_first : r.child_or_first;
  count = take_l ? l.count : r.count;
  return tl >= 0.0 || tr >= 0.0;
}

bool lane_pop_any(inout int sp, inout uint ref, inout uint count) {
  if (sp == 0) return false;
  --sp;
  ref = lane_stack_ref[sp] >> 8u;
  count = lane_stack_ref[sp] & 255u;
  return true;
}

HitItem lane_closest(FrameParams fp, vec3 org, vec3 dir, float tmax) {
  HitItem hit;
  hit.t = tmax;
  hit.u = 0.0;
  hit.v = 0.0;
  hit.prim = RAIO_NO_HIT;
  uint hit_id = 0u;  // Triangle.id of hit.prim once there is one
  WatertightRay wr = watertight_setup(dir);
  bool mt = (fp.flags & RAIO_FLAG_MT_EPSILON) != 0u;
  vec3 inv = safe_inverse(dir);
  bvec3 neg = lessThan(inv, vec3(0.0));
  BvhNode root = RAIO_NODE(0u);
  if (intersect_box_signs(org, inv, neg, root.bmin, root.bmax, hit.t * RAIO_T_MARGIN) < 0.0) return hit;
  lane_stack_tnear[0] = -1.0;  // the sentinel; its reference is never used (lane_pop returns false)
  int sp = 0;
  uint ref = root.child_or_first;
  uint count = root.count;
  while (true) {
    // Down to a leaf (or out of nodes), then that leaf's triangles: separate loops, so a lane
    // still descending does not make the others run a masked triangle test on every step.
    bool done = false;
    while (count == 0u) {
      if (!lane_descend(sp, ref, count, org, inv, neg, hit.t * RAIO_T_MARGIN) &&
          !lane_pop(sp, ref, count, hit.t * RAIO_T_MARGIN)) {
        done = true;
        break;
      }
    }
    if (done) break;
    for (uint i = ref; i < ref + count; ++i) {
      Triangle tri = RAIO_TRIANGLE(i);
      vec3 tuv;
      if (lane_intersect_one(tri, wr, org, dir, inv, neg, hit.t * RAIO_T_MARGIN, mt, tuv) &&
          (tuv.x < hit.t || (tuv.x == hit.t && hit.prim != RAIO_NO_HIT && tri.id < hit_id)) &&
          ((fp.flags & RAIO_FLAG_HIT_FILTER) == 0u || (tri.flags & (RAIO_TRI_ALPHA_MASK | RAIO_TRI_CULL_BACK)) == 0u ||
           hit_counts(fp.flags, tri, dir, tuv.y, tuv.z, true))) {
        hit.t = tuv.x;
        hit.u = tuv.y;
        hit.v = tuv.z;
        hit.prim = i;
        hit_id = tri.id;
      }
    }
    count = 0u;
    if (!lane_pop(sp, ref, count, hit.t * RAIO_T_MARGIN)) break;
  }
  return hit;
}

bool lane_any(FrameParams fp, vec3 org, vec3 dir, float tmax) {
  WatertightRay wr = watertight_setup(dir);
  bool mt = (fp.flags & RAIO_FLAG_MT_EPSILON) != 0u;
  vec3 inv = safe_inverse(dir);
  bvec3 neg = lessThan(inv, vec3(0.0));
  float bound = tmax * RAIO_T_MARGIN;
  BvhNode root = RAIO_NODE(0u);
  if (intersect_box_signs(org, inv, neg, root.bmin, root.bmax, bound) < 0.0) return false;
  int sp = 0;
  uint ref = root.child_or_first;
  uint count = root.count;
  while (true) {
    bool done = false;
    while (count == 0u) {
      if (!lane_descend_any(sp, ref, count, org, inv, neg, bound) && !lane_pop_any(sp, ref, count)) {
        done = true;
        break;
      }
    }
    if (done) break;
    for (uint i = ref; i < ref + count; ++i) {
      vec3 tuv;
      Triangle tri = RAIO_TRIANGLE(i);
      if (lane_intersect_one(tri, wr, org, dir, inv, neg, tmax, mt, tuv) &&
          ((fp.flags & RAIO_FLAG_HIT_FILTER) == 0u || (tri.flags & RAIO_TRI_ALPHA_MASK) == 0u ||
           hit_counts(fp.flags, tri, dir, tuv.y, tuv.z, false)))
        return true;
    }
    count = 0u;
    if (!lane_pop_any(sp, ref, count)) break;
  }
  return false;
}

HitItem trace_closest_lanes(FrameParams fp, vec3 org, vec3 dir, float tmax) {
  if ((fp.flags & RAIO_FLAG_USE_BVH) != 0u) return lane_closest(fp, org, dir, tmax);
  return trace_closest(fp, org, dir, tmax);
}

bool trace_any_lanes(FrameParams fp, vec3 org, vec3 dir, float tmax) {
  if ((fp.flags & RAIO_FLAG_USE_BVH) != 0u) return lane_any(fp, org, dir, tmax);
  return trace_any(fp, org, dir, tmax);
}
