// Coherent packets of P::W rays (16 on AVX-512, 8 on AVX2) over the 8-wide CPU layout: one SIMD
// lane per ray, a frustum (interval) test of each node's children for the whole packet first,
// then the exact per-lane box test of the children the frustum keeps, nearest child first, and
// leaves tested triangle by triangle against all the packet's lanes at once. Shadow rays towards
// one light (the renderer's slots of one light: stride light_count) run as such packets with an
// early exit per lane. Written once over two policies: P for the ray lanes (R vectors, M masks;
// cpu_simd_avx512.h, cpu_simd_avx2.h) and N for the 8 children of a node (Avx2V); instantiate only
// with policy types of internal linkage (see cpu_accel_kernels.h).
//
// Why the hits are the shared traversal's, bit for bit (the single-ray kernels' argument in
// cpu_accel_kernels.h carries over; what is new):
// - the frustum test never culls a box that a lane's own test accepts. All lanes of a packet
//   share the sign of each inverse direction, so per axis a lane's entry distance is
//   fl(fl(near - o) * inv) with the same plane; rounding is monotone in each operand, so
//   fl(fl(near - o_bound) * inv_bound) with the origin bound that makes the difference smallest
//   and the inverse bound picked by the difference's sign (the smaller of the two products) is
//   <= every lane's value, and likewise the exit bound is >=. If some lane has
//   max(entry, 0) <= min(exit, tmax) * pad, so do the bounds (with the largest lane tmax).
//   Inputs are finite (packets take finite lanes only; inverses are clamped), so no NaN arises;
// - the exact per-lane test is box_w's, lane for lane; a popped entry drops only lanes whose
//   bound fell below the entry's frustum distance, which their own test would fail too;
// - the triangle test is intersect_watertight's float operations lane for lane, with the ray's
//   rows per lane and the triangle's vertices broadcast, every reject in the scalar form;
//   hit_in_box the same (in_box_w's operations with the triangle's box broadcast); a lane
//   accepts by closer_hit (ties through the shared function), so each lane's hit is the
//   smallest t over the triangles it tests, ties to the lowest Triangle.id: the shared
//   traversal's, since every lane tests at least the triangles of every leaf its own binary
//   traversal reaches;
// - the watertight rows and the inverse directions are computed lane-wise with the scalar
//   code's operations (safe_rcp, watertight_setup: the same divisions and products by exact
//   0 and 1), so a packet's lanes use the very rows the single-ray code would;
// - hits on filtered triangles (cpu_accel_kernels.h) go through hit_counts' own decision: a
//   single-sided triangle's back face test is its expression lane for lane (glm::cross of the
//   group's exact vertex copies, then dot as glm rounds it, (x + y) + z, and > 0), and every lane
//   of an alpha-tested triangle calls hit_counts itself; as in list_closest the filter sees only
//   hits that closer_hit accepts, and shadow rays (list_any) apply the alpha test only.
#pragma once
#include <bit>
#include <cstdlib>
#include <cmath>
#include <memory>

#include "cpu_accel_kernels.h"

namespace raio::cpu::packet {

using kernels::Ray;
// Measured choices (environment knobs while they were tuned on this machine's kind):
inline constexpr int tLeaf = 3;         // a leaf entered by >= this many lanes is tested lane-wise, else ray by ray
inline constexpr int tSingle = 1;       // a subtree entered by <= this many lanes: single-ray traversal
inline constexpr bool tFar = true;      // any-hit packets enter the far child first
inline constexpr int tGroup = 3;        // an octant group of fewer lanes goes ray by ray
inline constexpr bool tLaneBox = true;  // the exact per-lane box test for inner children too, not leaves only
inline constexpr bool tUni = true;      // the short watertight form when the lanes share (kx, ky, kz)
inline constexpr bool tCull = true;     // a leaf's triangles culled by their own boxes against the frustum

template <class P>
inline typename P::R shear3(const typename P::R a[3], const typename P::R row[3]) {
  return P::add(P::add(P::mul(a[0], row[0]), P::mul(a[1], row[1])), P::mul(a[2], row[2]));
}

// Everything a packet's traversal reads and updates; large, so made once per batch and refilled.
template <class P, class N>
struct Packet {
  using R = typename P::R;
  static constexpr int W = P::W;
  R o[3], inv[3];          // box tests
  R rx[3], ry[3], rz[3];   // watertight rows (shear), per lane
  R sx, sy, sz;            // the shear factors the rows hold: dx / dz, dy / dz, 1 / dz
  unsigned zbits[3], swapbits, fastbits;  // lanes with kz == c; with d[kz] < 0; with 1 / dz finite
  // Per group: when all its lanes share (kx, ky, kz), the rows' exact zeros and ones are known
  // and the triangle test takes its short form (lane_triangle); op = o permuted to (kx, ky, kz).
  bool uniform = false;
  int kx = 0, ky = 1, kz = 2;
  R op[3];
  alignas(64) float ox[3][W], dx[3][W];
  alignas(64) float tm[W];    // box bound per lane: closest hit.t * margin, any-hit tmax * margin
  alignas(64) float ttri[W];  // any-hit: the triangle test's tmax
  alignas(64) float t[W], u[W], v[W];
  std::uint32_t prim[W];
  // Frustum of the lanes in play: per axis the origin bounds subtracted from the near and far
  // planes, the inverse direction's range, the planes' offsets in a node (by the octant).
  float o_near[3], o_far[3], inv_lo[3], inv_hi[3];
  int near_off[3], far_off[3];
  float tm_hi;     // max of tm over the lanes in play
  unsigned live;   // lanes still traced
  unsigned sr_ready = 0;  // lanes whose single-ray record below is filled
  Ray<N> sr[W];

  Ray<N>& single(int l) {
    if (!(sr_ready >> l & 1u)) {
      kernels::init_ray<N>(sr[l], glm::vec3(ox[0][l], ox[1][l], ox[2][l]), glm::vec3(dx[0][l], dx[1][l], dx[2][l]));
      sr_ready |= 1u << l;
    }
    return sr[l];
  }
};

// Lane-wise safe_inverse and watertight_setup of origins o and directions d.
template <class P, class N>
inline void setup_lanes(Packet<P, N>& pk, const typename P::R* o, const typename P::R* d) {
  using R = typename P::R;
  using M = typename P::M;
  R ad[3];
  const R one = P::set1(1.0f), zero = P::zero();
  for (int a = 0; a < 3; ++a) {
    pk.o[a] = o[a];
    P::store(pk.ox[a], o[a]);
    P::store(pk.dx[a], d[a]);
    ad[a] = P::abs(d[a]);
    // safe_rcp: |d| >= tiny ? 1 / d : (d >= 0 ? huge : -huge)
    R alt = P::blend(P::cmpge(d[a], zero), P::set1(-gpu::RAIO_HUGE_INV), P::set1(gpu::RAIO_HUGE_INV));
    pk.inv[a] = P::blend(P::cmpge(ad[a], P::set1(gpu::RAIO_TINY_DIR)), alt, P::div(one, d[a]));
  }
  // kz = (a.x > a.y) ? ((a.x > a.z) ? 0 : 2) : ((a.y > a.z) ? 1 : 2); kx = kz + 1, ky = kx + 1
  // (mod 3), swapped when d[kz] < 0. Indicator masks per axis c: Z[c] = (kz == c), etc.
  M mxy = P::cmpgt(ad[0], ad[1]), mxz = P::cmpgt(ad[0], ad[2]), myz = P::cmpgt(ad[1], ad[2]);
  M z0 = P::mand(mxy, mxz);
  M z1 = P::mandn(myz, mxy);
  M z2 = P::mandn(P::mandn(P::mask_of(~0u), z0), z1);
  M Z[3] = {z0, z1, z2};
  R dz = P::blend(z0, P::blend(z1, d[2], d[1]), d[0]);
  M swap = P::cmplt(dz, zero);
  M X0[3] = {z2, z0, z1}, Y0[3] = {z1, z2, z0};
  M X[3], Y[3];
  for (int c = 0; c < 3; ++c) {
    X[c] = P::mor(P::mand(swap, Y0[c]), P::mandn(X0[c], swap));
    Y[c] = P::mor(P::mand(swap, X0[c]), P::mandn(Y0[c], swap));
  }
  R dxv = P::blend(X[0], P::blend(X[1], d[2], d[1]), d[0]);
  R dyv = P::blend(Y[0], P::blend(Y[1], d[2], d[1]), d[0]);
  R sx = P::div(dxv, dz), sy = P::div(dyv, dz), sz = P::div(one, dz);
  pk.sx = sx;
  pk.sy = sy;
  pk.sz = sz;
  for (int c = 0; c < 3; ++c) pk.zbits[c] = P::bits(Z[c]);
  pk.swapbits = P::bits(swap);
  pk.fastbits = P::bits(P::cmpge(P::abs(dz), P::set1(1e-30f)));
  for (int c = 0; c < 3; ++c) {
    R ez = P::blend(Z[c], zero, one);
    pk.rx[c] = P::sub(P::blend(X[c], zero, one), P::mul(sx, ez));
    pk.ry[c] = P::sub(P::blend(Y[c], zero, one), P::mul(sy, ez));
    pk.rz[c] = P::mul(sz, ez);
  }
  pk.sr_ready = 0;
}

// The frustum of the lanes in `lanes` (all of one octant).
template <class P, class N>
inline void setup_frustum(Packet<P, N>& pk, unsigned lanes) {
  using R = typename P::R;
  const auto m = P::mask_of(lanes);
  const R inf = P::set1(INFINITY), ninf = P::set1(-INFINITY);
  for (int a = 0; a < 3; ++a) {
    float olo = P::hmin(P::blend(m, inf, pk.o[a])), ohi = P::hmax(P::blend(m, ninf, pk.o[a]));
    float ilo = P::hmin(P::blend(m, inf, pk.inv[a])), ihi = P::hmax(P::blend(m, ninf, pk.inv[a]));
    bool pos = ilo > 0.0f;  // the whole packet: one octant
    pk.o_near[a] = pos ? ohi : olo;
    pk.o_far[a] = pos ? olo : ohi;
    pk.inv_lo[a] = ilo;
    pk.inv_hi[a] = ihi;
    pk.near_off[a] = (pos ? a : 3 + a) * 8;
    pk.far_off[a] = (pos ? 3 + a : a) * 8;
  }
  const int l0 = __builtin_ctz(lanes);
  const int kz = (pk.zbits[0] >> l0 & 1u) ? 0 : (pk.zbits[1] >> l0 & 1u) ? 1 : 2;
  const unsigned sw = pk.swapbits & lanes;
  pk.uniform = tUni && (lanes & ~pk.zbits[kz]) == 0 && (sw == 0 || sw == lanes) && (lanes & ~pk.fastbits) == 0;
  if (pk.uniform) {
    pk.kz = kz;
    pk.kx = (kz + 1) % 3;
    pk.ky = (pk.kx + 1) % 3;
    if (sw) std::swap(pk.kx, pk.ky);
    pk.op[0] = pk.o[pk.kx];
    pk.op[1] = pk.o[pk.ky];
    pk.op[2] = pk.o[pk.kz];
  }
}

template <class P, class N>
inline float max_tm(const Packet<P, N>& pk, unsigned lanes) {
  return P::hmax(P::blend(P::mask_of(lanes), P::zero(), P::load(pk.tm)));
}

// Frustum test of a node's children: a conservative bound of every lane's box test (above).
template <class P, class N>
inline unsigned frustum_node(const NodeW<8>& nd, const Packet<P, N>& pk, float* tn_out) {
  using R = typename N::R;
  const float* base = nd.lo[0];
  R tn[3], tf[3];
  for (int a = 0; a < 3; ++a) {
    R dn = N::sub(N::load(base + pk.near_off[a]), N::set1(pk.o_near[a]));
    tn[a] = N::min(N::mul(dn, N::set1(pk.inv_lo[a])), N::mul(dn, N::set1(pk.inv_hi[a])));
    R df = N::sub(N::load(base + pk.far_off[a]), N::set1(pk.o_far[a]));
    tf[a] = N::max(N::mul(df, N::set1(pk.inv_lo[a])), N::mul(df, N::set1(pk.inv_hi[a])));
  }
  R tnear = N::max(N::max(tn[0], tn[1]), N::max(tn[2], N::zero()));
  R tfar = N::mul(N::min(N::min(tf[0], tf[1]), N::min(tf[2], N::set1(pk.tm_hi))), N::set1(gpu::RAIO_SLAB_PAD));
  N::store(tn_out, tnear);
  return unsigned(N::movemask(N::cmple(tnear, tfar))) & ((1u << nd.n) - 1u);
}

// box_w's test of child k for every lane (planes picked by the packet's octant).
template <class P, class N>
inline typename P::M lane_box(const NodeW<8>& nd, int k, const Packet<P, N>& pk, typename P::R tm) {
  using R = typename P::R;
  const float* base = nd.lo[0];
  R tn[3], tf[3];
  for (int a = 0; a < 3; ++a) {
    tn[a] = P::mul(P::sub(P::set1(base[pk.near_off[a] + k]), pk.o[a]), pk.inv[a]);
    tf[a] = P::mul(P::sub(P::set1(base[pk.far_off[a] + k]), pk.o[a]), pk.inv[a]);
  }
  R tnear = P::max(P::max(tn[0], tn[1]), P::max(tn[2], P::zero()));
  R tfar = P::mul(P::min(P::min(tf[0], tf[1]), P::min(tf[2], tm)), P::set1(gpu::RAIO_SLAB_PAD));
  return P::cmple(tnear, tfar);
}

// The triangle boxes of a group (hit_in_box: in_box_w's operand order).
template <class N>
struct GroupBoxes {
  alignas(32) float lo[3][8], hi[3][8];
  void fill(const TriW<8>& g) {
    for (int a = 0; a < 3; ++a) {
      auto v0 = N::load(g.v[a]), v1 = N::load(g.v[3 + a]), v2 = N::load(g.v[6 + a]);
      N::store(lo[a], N::min(v2, N::min(v1, v0)));
      N::store(hi[a], N::max(v2, N::max(v1, v0)));
    }
  }
};

// The triangles of a group whose own box the packet's frustum may reach by `bound`: a lane
// accepts a triangle only if hit_in_box passes (its box at t * margin), and t stays below the
// lane's bound, so with bound >= every lane's t * margin this culls no triangle any lane could
// accept (the frustum argument above, with the triangle's box for the node's).
template <class P, class N>
inline unsigned frustum_boxes(const GroupBoxes<N>& gb, const Packet<P, N>& pk, float bound) {
  using R = typename N::R;
  R tn[3], tf[3];
  for (int a = 0; a < 3; ++a) {
    const bool pos = pk.near_off[a] < 3 * 8;  // near plane at lo: the inverse is positive
    R dn = N::sub(N::load(pos ? gb.lo[a] : gb.hi[a]), N::set1(pk.o_near[a]));
    tn[a] = N::min(N::mul(dn, N::set1(pk.inv_lo[a])), N::mul(dn, N::set1(pk.inv_hi[a])));
    R df = N::sub(N::load(pos ? gb.hi[a] : gb.lo[a]), N::set1(pk.o_far[a]));
    tf[a] = N::max(N::mul(df, N::set1(pk.inv_lo[a])), N::mul(df, N::set1(pk.inv_hi[a])));
  }
  R tnear = N::max(N::max(tn[0], tn[1]), N::max(tn[2], N::zero()));
  R tfar = N::mul(N::min(N::min(tf[0], tf[1]), N::min(tf[2], N::set1(bound))), N::set1(gpu::RAIO_SLAB_PAD));
  return unsigned(N::movemask(N::cmple(tnear, tfar)));
}

// hit_in_box of triangle k of a group for every lane at its own t.
template <class P, class N>
inline typename P::M lane_in_box(const GroupBoxes<N>& gb, int k, const Packet<P, N>& pk, typename P::R t) {
  using R = typename P::R;
  R tb = P::mul(t, P::set1(gpu::RAIO_T_MARGIN));
  R tn[3], tf[3];
  for (int a = 0; a < 3; ++a) {
    R t0 = P::mul(P::sub(P::set1(gb.lo[a][k]), pk.o[a]), pk.inv[a]);
    R t1 = P::mul(P::sub(P::set1(gb.hi[a][k]), pk.o[a]), pk.inv[a]);
    tn[a] = P::min(t1, t0);
    tf[a] = P::max(t1, t0);
  }
  R tnear = P::max(P::max(P::zero(), tn[2]), P::max(tn[1], tn[0]));
  R tfar = P::mul(P::min(P::min(tb, tf[2]), P::min(tf[1], tf[0])), P::set1(gpu::RAIO_SLAB_PAD));
  return P::cmple(tnear, tfar);
}

// intersect_watertight of triangle k of group g against the lanes in act with per-lane tmax tm:
// returns the lanes that hit (before hit_in_box) with t, and ev, ew, 1/det for u, v.
template <class P, class N>
inline typename P::M lane_triangle(const TriW<8>& g, int k, const Packet<P, N>& pk, typename P::M act,
                                   typename P::R tm, typename P::R& t, typename P::R& ev_out,
                                   typename P::R& ew_out, typename P::R& inv_out) {
  using R = typename P::R;
  using M = typename P::M;
  const R zero = P::zero();
  R a[3], b[3], c[3];
  R ax, ay, bx, by, cx, cy, az, bz, cz;
  bool general = !pk.uniform;
  if (pk.uniform) {
    // Short form. row_x holds 1 at kx, -sx at kz and an exact +0 elsewhere, so the dot
    // a.x r.x + a.y r.y + a.z r.z rounds to a[kx] - a[kz] sx whenever that is not zero (adding
    // a signed zero to a non-zero value is exact); a zero result could differ in its sign
    // only, which can reach u or v, so such a triangle is redone in the general form below.
    // az = a[kz] sz likewise; its zero sign never matters (tt is then 0 or unchanged, and a
    // zero tt is rejected by ts <= 0 either way).
    for (int q = 0; q < 3; ++q) {
      const int axis = q == 0 ? pk.kx : q == 1 ? pk.ky : pk.kz;
      a[q] = P::sub(P::set1(g.v[axis][k]), pk.op[q]);
      b[q] = P::sub(P::set1(g.v[3 + axis][k]), pk.op[q]);
      c[q] = P::sub(P::set1(g.v[6 + axis][k]), pk.op[q]);
    }
    ax = P::sub(a[0], P::mul(a[2], pk.sx));
    ay = P::sub(a[1], P::mul(a[2], pk.sy));
    bx = P::sub(b[0], P::mul(b[2], pk.sx));
    by = P::sub(b[1], P::mul(b[2], pk.sy));
    cx = P::sub(c[0], P::mul(c[2], pk.sx));
    cy = P::sub(c[1], P::mul(c[2], pk.sy));
    M z = P::mor(P::mor(P::mor(P::cmpeq(ax, zero), P::cmpeq(ay, zero)), P::mor(P::cmpeq(bx, zero), P::cmpeq(by, zero))),
                 P::mor(P::cmpeq(cx, zero), P::cmpeq(cy, zero)));
    general = P::bits(P::mand(z, act)) != 0;
    az = P::mul(a[2], pk.sz);
    bz = P::mul(b[2], pk.sz);
    cz = P::mul(c[2], pk.sz);
  }
  if (general) {
    for (int q = 0; q < 3; ++q) {
      a[q] = P::sub(P::set1(g.v[q][k]), pk.o[q]);
      b[q] = P::sub(P::set1(g.v[3 + q][k]), pk.o[q]);
      c[q] = P::sub(P::set1(g.v[6 + q][k]), pk.o[q]);
    }
    ax = shear3<P>(a, pk.rx), ay = shear3<P>(a, pk.ry);
    bx = shear3<P>(b, pk.rx), by = shear3<P>(b, pk.ry);
    cx = shear3<P>(c, pk.rx), cy = shear3<P>(c, pk.ry);
    az = shear3<P>(a, pk.rz), bz = shear3<P>(b, pk.rz), cz = shear3<P>(c, pk.rz);
  }
  R eu = P::sub(P::mul(cx, by), P::mul(cy, bx));
  R ev = P::sub(P::mul(ax, cy), P::mul(ay, cx));
  R ew = P::sub(P::mul(bx, ay), P::mul(by, ax));
  M neg = P::mor(P::mor(P::cmplt(eu, zero), P::cmplt(ev, zero)), P::cmplt(ew, zero));
  M pos = P::mor(P::mor(P::cmpgt(eu, zero), P::cmpgt(ev, zero)), P::cmpgt(ew, zero));
  M ok = P::mandn(act, P::mand(neg, pos));
  if (!P::bits(ok)) return ok;
  R det = P::add(P::add(eu, ev), ew);
  ok = P::mandn(ok, P::cmpeq(det, zero));
  R tt = P::add(P::add(P::mul(eu, az), P::mul(ev, bz)), P::mul(ew, cz));
  // sgn = det < 0 ? -1 : 1; the product by it is exact, a flip of the sign bit.
  M dneg = P::cmplt(det, zero);
  R ts = P::blend(dneg, tt, P::neg(tt));
  R ds = P::blend(dneg, det, P::neg(det));
  ok = P::mandn(ok, P::mor(P::cmple(ts, zero), P::cmpge(ts, P::mul(tm, ds))));
  if (!P::bits(ok)) return ok;
  R inv = P::div(P::set1(1.0f), det);
  t = P::mul(tt, inv);
  ev_out = ev;
  ew_out = ew;
  inv_out = inv;
  return P::mand(ok, P::mand(P::cmpgt(t, zero), P::cmplt(t, tm)));
}

// hit_counts(closest = true) of triangle k of group g for the lanes in `cand`: the back-face
// test lane-wise, then the alpha test lane by lane. Returns the lanes whose hit counts.
template <class P, class N>
inline typename P::M filter_closest(const gpu::SceneView& scene, const TriW<8>& g, int k, GroupFilter gf,
                                    const Packet<P, N>& pk, typename P::M cand, typename P::R ev,
                                    typename P::R ew, typename P::R inv, std::uint32_t flags) {
  using R = typename P::R;
  if (gf.cull >> k & 1u) {
    const glm::vec3 v0(g.v[0][k], g.v[1][k], g.v[2][k]), v1(g.v[3][k], g.v[4][k], g.v[5][k]);
    const glm::vec3 v2(g.v[6][k], g.v[7][k], g.v[8][k]);
    const glm::vec3 nrm = glm::cross(v1 - v0, v2 - v0);
    R dot = P::add(P::add(P::mul(P::set1(nrm.x), P::load(pk.dx[0])), P::mul(P::set1(nrm.y), P::load(pk.dx[1]))),
                   P::mul(P::set1(nrm.z), P::load(pk.dx[2])));
    cand = P::mandn(cand, P::cmpgt(dot, P::zero()));
  }
  unsigned keep = P::bits(cand);
  if ((gf.alpha >> k & 1u) && keep) {
    alignas(64) float u[P::W], v[P::W];
    P::store(u, P::mul(ev, inv));
    P::store(v, P::mul(ew, inv));
    const gpu::Triangle& tri = scene.triangles[g.prim[k]];
    for (unsigned m = keep; m; m &= m - 1) {
      int l = __builtin_ctz(m);
      const glm::vec3 dir(pk.dx[0][l], pk.dx[1][l], pk.dx[2][l]);
      if (!gpu::hit_counts(scene, flags, tri, dir, u[l], v[l], true)) keep &= ~(1u << l);
    }
    cand = P::mask_of(keep);
  }
  return cand;
}

// hit_counts(closest = false) of alpha-tested triangle k for the lanes in hb (shadow rays).
template <class P, class N>
inline unsigned filter_any(const gpu::SceneView& scene, const TriW<8>& g, int k, const Packet<P, N>& pk,
                           unsigned hb, typename P::R ev, typename P::R ew, typename P::R inv, std::uint32_t flags) {
  alignas(64) float u[P::W], v[P::W];
  P::store(u, P::mul(ev, inv));
  P::store(v, P::mul(ew, inv));
  const gpu::Triangle& tri = scene.triangles[g.prim[k]];
  for (unsigned m = hb; m; m &= m - 1) {
    int l = __builtin_ctz(m);
    const glm::vec3 dir(pk.dx[0][l], pk.dx[1][l], pk.dx[2][l]);
    if (!gpu::hit_counts(scene, flags, tri, dir, u[l], v[l], false)) hb &= ~(1u << l);
  }
  return hb;
}

// list_closest over a leaf for the lanes in `lanes`, triangle by triangle.
template <class P, class N>
inline void leaf_closest_lanes(const gpu::SceneView& scene, const TriW<8>* g, std::uint32_t ng, Packet<P, N>& pk,
                               unsigned lanes, const GroupFilter* gf, std::uint32_t flags) {
  using R = typename P::R;
  using M = typename P::M;
  R tm = P::load(pk.tm), ht = P::load(pk.t), hu = P::load(pk.u), hv = P::load(pk.v);
  const M act = P::mask_of(lanes);
  const float bound = pk.tm_hi * gpu::RAIO_T_MARGIN;  // >= every lane's t * margin below
  bool changed = false;
  for (std::uint32_t j = 0; j < ng; ++j) {
    const TriW<8>& grp = g[j];
    GroupBoxes<N> gb;
    gb.fill(grp);
    unsigned valid = ~unsigned(N::movemask(N::is_pad(grp.prim))) & (tCull ? frustum_boxes(gb, pk, bound) : 0xffu) & 0xffu;
    for (; valid; valid &= valid - 1) {
      int k = __builtin_ctz(valid);
      R t, ev, ew, inv;
      M hit = lane_triangle<P, N>(grp, k, pk, act, tm, t, ev, ew, inv);
      if (!P::bits(hit)) continue;
      hit = P::mand(hit, lane_in_box<P, N>(gb, k, pk, t));
      if (!P::bits(hit)) continue;
      M closer = P::mand(hit, P::cmplt(t, ht));
      unsigned tie = P::bits(P::mand(hit, P::cmpeq(t, ht)));
      std::uint32_t id = grp.prim[k];
      if (tie) {
        alignas(64) float tv[P::W];
        P::store(tv, t);
        unsigned won = 0;
        for (; tie; tie &= tie - 1) {
          int l = __builtin_ctz(tie);
          gpu::HitItem h{pk.t[l], 0.0f, 0.0f, pk.prim[l]};
          if (gpu::closer_hit(scene, tv[l], id, h)) won |= 1u << l;
        }
        closer = P::mor(closer, P::mask_of(won));
      }
      if (gf && ((gf[j].cull | gf[j].alpha) >> k & 1u) && P::bits(closer))
        closer = filter_closest<P, N>(scene, grp, k, gf[j], pk, closer, ev, ew, inv, flags);
      unsigned cb = P::bits(closer);
      if (!cb) continue;
      ht = P::blend(closer, ht, t);
      hu = P::blend(closer, hu, P::mul(ev, inv));
      hv = P::blend(closer, hv, P::mul(ew, inv));
      tm = P::blend(closer, tm, P::mul(t, P::set1(gpu::RAIO_T_MARGIN)));
      for (; cb; cb &= cb - 1) pk.prim[__builtin_ctz(cb)] = id;
      P::store(pk.t, ht);  // the tie check above reads the current t
      changed = true;
    }
  }
  if (changed) {
    P::store(pk.t, ht);
    P::store(pk.u, hu);
    P::store(pk.v, hv);
    P::store(pk.tm, tm);
  }
}

// list_any over a leaf for the lanes in `lanes`; returns the lanes found blocked.
template <class P, class N>
inline unsigned leaf_any_lanes(const gpu::SceneView& scene, const TriW<8>* g, std::uint32_t ng, const Packet<P, N>& pk,
                               unsigned lanes, const GroupFilter* gf, std::uint32_t flags) {
  using R = typename P::R;
  using M = typename P::M;
  const R tt = P::load(pk.ttri);
  M act = P::mask_of(lanes);
  unsigned blocked = 0;
  for (std::uint32_t j = 0; j < ng; ++j) {
    const TriW<8>& grp = g[j];
    GroupBoxes<N> gb;
    gb.fill(grp);
    // tm = ttri * margin >= every lane's t * margin (t < ttri).
    unsigned valid = ~unsigned(N::movemask(N::is_pad(grp.prim))) & (tCull ? frustum_boxes(gb, pk, pk.tm_hi) : 0xffu) & 0xffu;
    for (; valid; valid &= valid - 1) {
      int k = __builtin_ctz(valid);
      R t, ev, ew, inv;
      M hit = lane_triangle<P, N>(grp, k, pk, act, tt, t, ev, ew, inv);
      if (!P::bits(hit)) continue;
      unsigned hb = P::bits(P::mand(hit, lane_in_box<P, N>(gb, k, pk, t)));
      if (hb && gf && (gf[j].alpha >> k & 1u)) hb = filter_any<P, N>(scene, grp, k, pk, hb, ev, ew, inv, flags);
      if (!hb) continue;
      blocked |= hb;
      act = P::mandn(act, P::mask_of(hb));
      if (!P::bits(act)) return blocked;
    }
  }
  return blocked;
}

// Below this many lanes a leaf is tested ray by ray (8 triangles per SIMD test), and a subtree
// entered by one lane is finished by that lane's single-ray traversal.
inline constexpr int kLeafLanes = 3;

struct Entry {
  std::uint32_t child;
  float tn;        // frustum entry distance: <= every lane's own
  unsigned mask;   // lanes whose own test reached the child
};

// Closest hit (Any = false) or any hit (Any = true) for the lanes in pk.live from the root.
template <bool Any, class P, class N>
inline void traverse(const AccelW<8>& d, const gpu::SceneView& scene, const HitFilter& f, Packet<P, N>& pk) {
  using R = typename P::R;
  using M = typename P::M;
  const TriW<8>* groups = d.groups.data();
  const NodeW<8>* nodes = d.nodes.data();
  const R pad = P::set1(gpu::RAIO_SLAB_PAD);
  Entry stack[8 * gpu::RAIO_BVH_STACK];
  int sp = 0;
  std::uint32_t cur = 0;
  unsigned mask = pk.live;
  pk.tm_hi = max_tm(pk, pk.live);

  auto single = [&](int l, std::uint32_t node) {
    Ray<N>& r = pk.single(l);
    if constexpr (Any) {
      float tm = pk.tm[l], tt = pk.ttri[l];
      bool hit = kernels::traverse<N>(
          d, r, [&] { return tm; },
          [&](const TriW<8>* g, std::uint32_t ng) {
            return kernels::leaf_any<N>(scene, g, ng, r, tt, kernels::leaf_filter(d, f, g), f.flags);
          },
          node);
      if (hit) pk.live &= ~(1u << l);
    } else {
      gpu::HitItem h{pk.t[l], pk.u[l], pk.v[l], pk.prim[l]};
      kernels::traverse<N>(
          d, r, [&] { return h.t * gpu::RAIO_T_MARGIN; },
          [&](const TriW<8>* g, std::uint32_t ng) {
            kernels::leaf_closest<N>(scene, g, ng, r, h, kernels::leaf_filter(d, f, g), f.flags);
            return false;
          },
          node);
      pk.t[l] = h.t;
      pk.u[l] = h.u;
      pk.v[l] = h.v;
      pk.prim[l] = h.prim;
      pk.tm[l] = h.t * gpu::RAIO_T_MARGIN;
    }
  };
  // Tests a leaf for lanes m; false when no lane is left (any-hit).
  auto leaf = [&](std::uint32_t c, unsigned m) {
    const TriW<8>* g = groups + (c & kFirstMask);
    std::uint32_t ng = (c & ~kLeafBit) >> kGroupShift;
    const GroupFilter* gf = f.groups ? f.groups + (c & kFirstMask) : nullptr;
    if (__builtin_popcount(m) >= tLeaf) {
      if constexpr (Any) {
        pk.live &= ~leaf_any_lanes<P, N>(scene, g, ng, pk, m, gf, f.flags);
      } else {
        leaf_closest_lanes<P, N>(scene, g, ng, pk, m, gf, f.flags);
        pk.tm_hi = max_tm(pk, pk.live);
      }
    } else {
      for (; m; m &= m - 1) {
        int l = __builtin_ctz(m);
        Ray<N>& r = pk.single(l);
        if constexpr (Any) {
          if (kernels::leaf_any<N>(scene, g, ng, r, pk.ttri[l], gf, f.flags)) pk.live &= ~(1u << l);
        } else {
          gpu::HitItem h{pk.t[l], pk.u[l], pk.v[l], pk.prim[l]};
          kernels::leaf_closest<N>(scene, g, ng, r, h, gf, f.flags);
          pk.t[l] = h.t;
          pk.u[l] = h.u;
          pk.v[l] = h.v;
          pk.prim[l] = h.prim;
          pk.tm[l] = h.t * gpu::RAIO_T_MARGIN;
        }
      }
      if constexpr (!Any) pk.tm_hi = max_tm(pk, pk.live);
    }
    return pk.live != 0;
  };

  while (true) {
    if (__builtin_popcount(mask) <= tSingle) {
      for (unsigned m = mask; m; m &= m - 1) single(__builtin_ctz(m), cur);
      if (!pk.live) return;
      goto pop;
    }
    {
      const NodeW<8>& nd = nodes[cur];
      alignas(32) float tnf[8];
      unsigned cm = frustum_node<P, N>(nd, pk, tnf);
      if (!cm) goto pop;
      const R tm = P::load(pk.tm);
      const M act = P::mask_of(mask);
      Entry hit[8];
      int nh = 0;
      for (; cm; cm &= cm - 1) {
        int k = __builtin_ctz(cm);
        unsigned m = (tLaneBox || (nd.child[k] & kLeafBit)) ? P::bits(P::mand(act, lane_box<P, N>(nd, k, pk, tm))) : mask;
        hit[nh] = Entry{nd.child[k], tnf[k], m};
        nh += m != 0;
      }
      if (nh == 0) goto pop;
      int near = 0;
      for (int j = 1; j < nh; ++j)
        if ((Any && tFar) ? hit[j].tn > hit[near].tn : hit[j].tn < hit[near].tn) near = j;
      // The others farthest first (insertion by decreasing entry distance).
      int base = sp;
      for (int j = 0; j < nh; ++j) {
        if (j == near) continue;
        int q = sp++;
        while (q > base && ((Any && tFar) ? stack[q - 1].tn > hit[j].tn : stack[q - 1].tn < hit[j].tn)) {
          stack[q] = stack[q - 1];
          --q;
        }
        stack[q] = hit[j];
      }
      std::uint32_t c = hit[near].child;
      if (!(c & kLeafBit)) {
        cur = c;
        mask = hit[near].mask;
        continue;
      }
      if (!leaf(c, hit[near].mask)) return;
    }
  pop:
    while (true) {
      if (sp == 0) return;
      const Entry e = stack[--sp];
      unsigned m = e.mask & pk.live;
      if (!Any && m) m &= P::bits(P::cmple(P::set1(e.tn), P::mul(P::load(pk.tm), pad)));
      if (!m) continue;
      if (!(e.child & kLeafBit)) {
        cur = e.child;
        mask = m;
        break;
      }
      if (!leaf(e.child, m)) return;
    }
  }
}

// Loads lanes from 48-byte items (RayItem, ShadowItem: origin, tmax, dir at the same offsets)
// at float offsets idx[l] from base, and sets up the packet's rays. Returns the lanes worth a
// packet (finite origin and direction, a positive bound: others go to the single-ray kernels,
// which follow the shared code on any input) and, per axis, the lanes whose inverse direction
// is negative (safe_rcp's sign: d >= 0 gives +).
template <class P, class N>
inline unsigned load_lanes(Packet<P, N>& pk, const float* base, const std::int32_t* idx, unsigned valid,
                           typename P::R& tmax, unsigned neg[3]) {
  using R = typename P::R;
  using M = typename P::M;
  R o[3], d[3];
  for (int a = 0; a < 3; ++a) {
    o[a] = P::gather(base + a, idx);
    d[a] = P::gather(base + 4 + a, idx);
  }
  tmax = P::gather(base + 3, idx);
  M ok = P::mand(P::mask_of(valid), P::cmpgt(tmax, P::zero()));
  for (int a = 0; a < 3; ++a) {
    ok = P::mand(ok, P::mand(P::finite(o[a]), P::finite(d[a])));
    neg[a] = ~P::bits(P::cmpge(d[a], P::zero()));
  }
  setup_lanes(pk, o, d);
  return P::bits(ok);
}

// Splits the packable lanes by octant and runs each group of at least kLeafLanes lanes as a
// packet; returns the lanes left over (for the single-ray kernels) and, for any-hit, sets
// `blocked` to the packet lanes found occluded.
template <bool Any, class P, class N>
inline unsigned run_groups(const AccelW<8>& d, const gpu::SceneView& scene, const HitFilter& f, Packet<P, N>& pk,
                           unsigned lanes, const unsigned neg[3], unsigned& blocked) {
  unsigned rest = lanes, left = 0;
  blocked = 0;
  while (rest) {
    int l0 = __builtin_ctz(rest);
    unsigned grp = rest;
    for (int a = 0; a < 3; ++a) grp &= (neg[a] >> l0 & 1u) ? neg[a] : ~neg[a];
    rest &= ~grp;
    if (__builtin_popcount(grp) < tGroup) {
      left |= grp;
      continue;
    }
    setup_frustum(pk, grp);
    pk.live = grp;
    traverse<Any>(d, scene, f, pk);
    blocked |= grp & ~pk.live;
  }
  return left;
}

template <class P, class N>
inline void closest_packets(const AccelW<8>& d, const gpu::SceneView& scene, const HitFilter& f,
                            const gpu::RayItem* rays, gpu::HitItem* hits, std::size_t n) {
  using R = typename P::R;
  constexpr int W = P::W;
  constexpr int kItem = sizeof(gpu::RayItem) / sizeof(float);
  auto pk = std::make_unique<Packet<P, N>>();
  alignas(64) std::int32_t idx[W];
  const R no_hit = P::set1(std::bit_cast<float>(gpu::RAIO_NO_HIT));
  for (std::size_t i = 0; i < n; i += W) {
    const int cnt = int(std::min<std::size_t>(W, n - i));
    // The rays two packets ahead and the hits of the next: a packet reads its rays by gathers,
    // which the hardware prefetcher does not follow as it does a loop of loads.
    if (i + 3 * W <= n) {
      const char* ahead = reinterpret_cast<const char*>(rays + i + 2 * W);
      for (std::size_t b = 0; b < W * sizeof(gpu::RayItem); b += 64) __builtin_prefetch(ahead + b, 0, 3);
      const char* out = reinterpret_cast<const char*>(hits + i + W);
      for (std::size_t b = 0; b < W * sizeof(gpu::HitItem); b += 64) __builtin_prefetch(out + b, 1, 3);
    }
    for (int l = 0; l < W; ++l) idx[l] = std::min(l, cnt - 1) * kItem;  // padding repeats the last
    const unsigned valid = cnt == 32 ? ~0u : (1u << cnt) - 1u;
    R tmax;
    unsigned neg[3];
    unsigned ok = load_lanes(*pk, reinterpret_cast<const float*>(rays + i), idx, valid, tmax, neg);
    P::store(pk->t, tmax);
    P::store(pk->tm, P::mul(tmax, P::set1(gpu::RAIO_T_MARGIN)));
    P::store(pk->u, P::zero());
    P::store(pk->v, P::zero());
    P::store(reinterpret_cast<float*>(pk->prim), no_hit);
    unsigned blocked;
    unsigned single = run_groups<false>(d, scene, f, *pk, ok, neg, blocked) | (~ok & valid);
    for (int l = 0; l < cnt; ++l) hits[i + l] = gpu::HitItem{pk->t[l], pk->u[l], pk->v[l], pk->prim[l]};
    for (; single; single &= single - 1) {
      int l = __builtin_ctz(single);
      kernels::closest_batch<N>(d, scene, f, rays + i + l, hits + i + l, 1);
    }
  }
}

// Occlusion over the renderer's shadow slots (slot = ray * stride + light): each light's slots
// form the packets, so a packet's rays share their end point; empty slots (tmax <= 0) are
// skipped and left unoccluded. Any stride gives the same answers; this one is fast.
template <class P, class N>
inline void any_packets(const AccelW<8>& d, const gpu::SceneView& scene, const HitFilter& f,
                        const gpu::ShadowItem* shadows, std::uint8_t* occluded, std::size_t n, std::size_t stride) {
  using R = typename P::R;
  constexpr int W = P::W;
  constexpr int kItem = sizeof(gpu::ShadowItem) / sizeof(float);
  auto pk = std::make_unique<Packet<P, N>>();
  alignas(64) std::int32_t idx[W];
  std::size_t slot[W];
  for (std::size_t i = 0; i < n; ++i) occluded[i] = 0;
  if (stride == 0 || n % stride != 0) stride = 1;
  const float* base = reinterpret_cast<const float*>(shadows);
  for (std::size_t l0 = 0; l0 < stride; ++l0) {
    std::size_t next = l0;
    while (next < n) {
      int cnt = 0;
      for (; next < n && cnt < W; next += stride)
        if (shadows[next].tmax > 0.0f) slot[cnt++] = next;
      // The slots of the next packet (the loop above only read their tmax word).
      if (next + 2 * W * stride <= n) {
        const char* ahead = reinterpret_cast<const char*>(shadows + next + W * stride);
        for (std::size_t b = 0; b < W * stride * sizeof(gpu::ShadowItem); b += 64) __builtin_prefetch(ahead + b, 0, 3);
      }
      if (cnt == 0) break;
      // Offsets from the first slot, so they fit the gather's 32-bit indices.
      const float* b0 = base + slot[0] * kItem;
      for (int l = 0; l < W; ++l) idx[l] = std::int32_t((slot[std::min(l, cnt - 1)] - slot[0]) * kItem);
      const unsigned valid = (1u << cnt) - 1u;
      R tmax;
      unsigned neg[3];
      unsigned ok = load_lanes(*pk, b0, idx, valid, tmax, neg);
      P::store(pk->ttri, tmax);
      P::store(pk->tm, P::mul(tmax, P::set1(gpu::RAIO_T_MARGIN)));
      unsigned blocked;
      unsigned single = run_groups<true>(d, scene, f, *pk, ok, neg, blocked) | (~ok & valid);
      for (unsigned m = blocked; m; m &= m - 1) occluded[slot[__builtin_ctz(m)]] = 1;
      for (; single; single &= single - 1) {
        int l = __builtin_ctz(single);
        kernels::any_batch<N>(d, scene, f, shadows + slot[l], occluded + slot[l], 1);
      }
    }
  }
}

}  // namespace raio::cpu::packet
