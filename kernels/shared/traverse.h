// Closest-hit and any-hit queries over the scene: the brute-force triangle list (the paper's
// method, kept for tiny scenes and as the oracle of every BVH test) and the flattened BVH.
#ifndef RAIO_TRAVERSE_H
#define RAIO_TRAVERSE_H
#include "box_intersect.h"
#include "layout.h"
#include "scene_access.h"
#include "shading_inputs.h"
#include "triangle_intersect.h"

RAIO_NAMESPACE_BEGIN

RAIO_CONST float RAIO_FAR = 3.0e38f;
// Traversal stack; the builder bounds tree depth below this (see engine/bvh_build.cpp).
RAIO_CONST int RAIO_BVH_STACK = 64;

// Below this a direction component's reciprocal would overflow to inf (or the component is
// zero), and (bmin - org) * inf is NaN when the origin lies on the slab plane. A finite stand-in
// of the right sign gives 0 there instead (the plane counts as inside: conservative) and
// changes slab distances only beyond 1e37 / |bmin - org|, far past any scene.
RAIO_CONST float RAIO_TINY_DIR = 1.0e-37f;
RAIO_CONST float RAIO_HUGE_INV = 1.0e37f;

RAIO_FN float safe_rcp(float d) {
  if (abs(d) >= RAIO_TINY_DIR) return 1.0f / d;
  return (d >= 0.0f) ? RAIO_HUGE_INV : -RAIO_HUGE_INV;
}

RAIO_FN vec3 safe_inverse(vec3 d) { return vec3(safe_rcp(d.x), safe_rcp(d.y), safe_rcp(d.z)); }

// Every distance bound a query compares against is widened by this factor (1 + 2^-12):
// triangles are tested up to hit.t * margin so that one at exactly hit.t is not lost to the
// test's own rounded early-out (ties are then settled exactly, below), and boxes are tested
// up to hit.t * margin so that a hit accepted by hit_in_box is never culled (next comment).
RAIO_CONST float RAIO_T_MARGIN = 1.000244140625f;

// A hit counts only if the ray reaches the triangle's own bounding box by t * margin. Near-
// degenerate triangles otherwise report "hits" far outside themselves (their plane is rounding
// noise). Because the slab test is monotone in the box and every BVH box contains its
// triangles' boxes, a hit that passes here also passes every box test on its way from the root
// (tested at hit.t * margin >= t * margin): the BVH can never lose a hit that the list finds.
RAIO_FN bool hit_in_box(RAIO_IN(Triangle) tri, vec3 org, vec3 dir, float t) {
  vec3 lo = min(min(tri.v0, tri.v1), tri.v2);
  vec3 hi = max(max(tri.v0, tri.v1), tri.v2);
  return intersect_box(org, safe_inverse(dir), lo, hi, t * RAIO_T_MARGIN) >= 0.0f;
}

RAIO_FN bool intersect_one(RAIO_IN(Triangle) tri, RAIO_IN(WatertightRay) wr, vec3 org, vec3 dir,
                           float tmax, bool mt_epsilon, RAIO_OUT(vec3) tuv) {
  bool hit = mt_epsilon ? intersect_mt_epsilon(org, dir, tri.v0, tri.v1, tri.v2, tmax, tuv)
                        : intersect_watertight(wr, org, tri.v0, tri.v1, tri.v2, tmax, tuv);
  return hit && hit_in_box(tri, org, dir, tuv.x);
}

// The closest hit is the smallest t, ties (coincident triangles, a ray through a shared edge)
// going to the lowest Triangle.id. The result is then a property of the scene, not of the
// order a method visits triangles in, so the list and the BVH return the same hit.
RAIO_FN bool closer_hit(RAIO_SCENE_PARAMS float t, uint i, RAIO_IN(HitItem) hit) {
  if (t < hit.t) return true;
  return t == hit.t && hit.prim != RAIO_NO_HIT && RAIO_TRIANGLE(i).id < RAIO_TRIANGLE(hit.prim).id;
}

// hit.t must hold the current tmax on entry; it is lowered on every closer hit.
// flags: the frame's; with RAIO_FLAG_HIT_FILTER a hit must also pass hit_counts (alpha
// cut-outs, back faces of single-sided surfaces).
RAIO_FN void list_closest(RAIO_SCENE_PARAMS uint first, uint count, vec3 org, vec3 dir,
                          RAIO_IN(WatertightRay) wr, bool mt_epsilon, uint flags, RAIO_INOUT(HitItem) hit) {
  for (uint i = first; i < first + count; ++i) {
    vec3 tuv;
    Triangle tri = RAIO_TRIANGLE(i);
    if (intersect_one(tri, wr, org, dir, hit.t * RAIO_T_MARGIN, mt_epsilon, tuv) &&
        closer_hit(RAIO_SCENE_ARGS tuv.x, i, hit) &&
        ((flags & RAIO_FLAG_HIT_FILTER) == 0u || (tri.flags & (RAIO_TRI_ALPHA_MASK | RAIO_TRI_CULL_BACK)) == 0u ||
         hit_counts(RAIO_SCENE_ARGS flags, tri, dir, tuv.y, tuv.z, true))) {
      hit.t = tuv.x;
      hit.u = tuv.y;
      hit.v = tuv.z;
      hit.prim = i;
    }
  }
}

RAIO_FN bool list_any(RAIO_SCENE_PARAMS uint first, uint count, vec3 org, vec3 dir,
                      RAIO_IN(WatertightRay) wr, bool mt_epsilon, uint flags, float tmax) {
  for (uint i = first; i < first + count; ++i) {
    vec3 tuv;
    Triangle tri = RAIO_TRIANGLE(i);
    if (intersect_one(tri, wr, org, dir, tmax, mt_epsilon, tuv) &&
        ((flags & RAIO_FLAG_HIT_FILTER) == 0u || (tri.flags & RAIO_TRI_ALPHA_MASK) == 0u ||
         hit_counts(RAIO_SCENE_ARGS flags, tri, dir, tuv.y, tuv.z, false)))
      return true;
  }
  return false;
}

// Node convention: interior nodes have count == 0 and children at child_or_first and
// child_or_first + 1; leaves hold triangles [child_or_first, child_or_first + count).
RAIO_FN void bvh_closest(RAIO_SCENE_PARAMS vec3 org, vec3 dir, RAIO_IN(WatertightRay) wr,
                         bool mt_epsilon, uint flags, RAIO_INOUT(HitItem) hit) {
  vec3 inv = safe_inverse(dir);
  uint stack[RAIO_BVH_STACK];
  int sp = 0;
  uint node = 0u;
  if (intersect_box(org, inv, RAIO_NODE(0).bmin, RAIO_NODE(0).bmax, hit.t * RAIO_T_MARGIN) < 0.0f) return;
  while (true) {
    BvhNode n = RAIO_NODE(node);
    if (n.count > 0u) {
      list_closest(RAIO_SCENE_ARGS n.child_or_first, n.count, org, dir, wr, mt_epsilon, flags, hit);
    } else {
      uint l = n.child_or_first;
      uint r = l + 1u;
      float tmax = hit.t * RAIO_T_MARGIN;
      float tl = intersect_box(org, inv, RAIO_NODE(l).bmin, RAIO_NODE(l).bmax, tmax);
      float tr = intersect_box(org, inv, RAIO_NODE(r).bmin, RAIO_NODE(r).bmax, tmax);
      if (tl >= 0.0f && tr >= 0.0f) {
        // Near child first; the far one waits on the stack.
        uint near_node = (tl <= tr) ? l : r;
        uint far_node = (tl <= tr) ? r : l;
        stack[sp] = far_node;
        ++sp;
        node = near_node;
        continue;
      }
      if (tl >= 0.0f) {
        node = l;
        continue;
      }
      if (tr >= 0.0f) {
        node = r;
        continue;
      }
    }
    // Pop, skipping nodes now farther than the closest hit.
    bool found = false;
    while (sp > 0) {
      --sp;
      uint cand = stack[sp];
      if (intersect_box(org, inv, RAIO_NODE(cand).bmin, RAIO_NODE(cand).bmax, hit.t * RAIO_T_MARGIN) >= 0.0f) {
        node = cand;
        found = true;
        break;
      }
    }
    if (!found) return;
  }
}

RAIO_FN bool bvh_any(RAIO_SCENE_PARAMS vec3 org, vec3 dir, RAIO_IN(WatertightRay) wr,
                     bool mt_epsilon, uint flags, float tmax) {
  vec3 inv = safe_inverse(dir);
  uint stack[RAIO_BVH_STACK];
  int sp = 0;
  stack[sp] = 0u;
  ++sp;
  while (sp > 0) {
    --sp;
    BvhNode n = RAIO_NODE(stack[sp]);
    if (intersect_box(org, inv, n.bmin, n.bmax, tmax * RAIO_T_MARGIN) < 0.0f) continue;
    if (n.count > 0u) {
      if (list_any(RAIO_SCENE_ARGS n.child_or_first, n.count, org, dir, wr, mt_epsilon, flags, tmax))
        return true;
    } else {
      stack[sp] = n.child_or_first;
      ++sp;
      stack[sp] = n.child_or_first + 1u;
      ++sp;
    }
  }
  return false;
}

// The two queries every backend asks, choosing the method from FrameParams.flags.
RAIO_FN HitItem trace_closest(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, vec3 org, vec3 dir,
                              float tmax) {
  HitItem hit;
  hit.t = tmax;
  hit.u = 0.0f;
  hit.v = 0.0f;
  hit.prim = RAIO_NO_HIT;
  WatertightRay wr = watertight_setup(dir);
  bool mt = (fp.flags & RAIO_FLAG_MT_EPSILON) != 0u;
  if ((fp.flags & RAIO_FLAG_USE_BVH) != 0u)
    bvh_closest(RAIO_SCENE_ARGS org, dir, wr, mt, fp.flags, hit);
  else
    list_closest(RAIO_SCENE_ARGS 0u, fp.triangle_count, org, dir, wr, mt, fp.flags, hit);
  return hit;
}

RAIO_FN bool trace_any(RAIO_SCENE_PARAMS RAIO_IN(FrameParams) fp, vec3 org, vec3 dir, float tmax) {
  WatertightRay wr = watertight_setup(dir);
  bool mt = (fp.flags & RAIO_FLAG_MT_EPSILON) != 0u;
  if ((fp.flags & RAIO_FLAG_USE_BVH) != 0u) return bvh_any(RAIO_SCENE_ARGS org, dir, wr, mt, fp.flags, tmax);
  return list_any(RAIO_SCENE_ARGS 0u, fp.triangle_count, org, dir, wr, mt, fp.flags, tmax);
}

RAIO_NAMESPACE_END
#endif
