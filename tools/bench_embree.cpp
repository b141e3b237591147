// Races Raio's CPU intersect/occlude stages against Embree 3 on identical rays: the camera's
// primary rays at a given resolution and the shadow rays of their hits (towards every light),
// 1 and 2 threads, methods interleaved within each repetition, medians reported. Also checks
// that both find the same hits and compares build times. With --crossover it instead measures
// list vs BVH frame time over growing triangle counts (docs/accel-crossover.md).
//
//   bench_embree [--width 1024 --height 1024 --reps 5] SCENE...
//   bench_embree --crossover
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <embree3/rtcore.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "cpu/cpu_intersect.h"
#include "engine/camera_setup.h"
#include "engine/error.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/stages.h"
#include "scenes/scene_source.h"

using namespace raio;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kBatch = 4096;  // rays per task, as the CPU backend batches them
// --only raio|embree runs one side alone (for perf); its ratios are then meaningless.
std::string g_only;
std::vector<int> g_threads = {1, 2};  // --threads N runs one count only

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Workload {
  PreparedScene prep;
  cpu::CpuAccel accel;
  gpu::SceneView view;
  gpu::FrameParams fp{};
  std::vector<gpu::RayItem> primary;
  std::vector<gpu::ShadowItem> shadow;  // only items with tmax > 0
};

gpu::SceneView view_of(const PreparedScene& p) {
  gpu::SceneView v;
  v.triangles = p.triangles.data();
  v.nodes = p.nodes.empty() ? nullptr : p.nodes.data();
  v.normals = p.normals.empty() ? nullptr : p.normals.data();
  v.materials = p.materials.data();
  v.lights = p.lights.data();
  return v;
}

template <class F>
void batched(std::size_t n, F f) {
  tbb::parallel_for(std::size_t(0), (n + kBatch - 1) / kBatch, [&](std::size_t b) {
    std::size_t lo = b * kBatch;
    f(lo, std::min(kBatch, n - lo));
  });
}

void make_rays(const Scene& scene, Workload& w, std::uint32_t width, std::uint32_t height) {
  CameraDesc desc = scene.cameras.empty() ? auto_frame(scene.bounds) : scene.cameras.front();
  gpu::Camera cam = make_camera(desc, width, height);
  if (w.prep.lights.empty()) w.prep.lights.push_back(default_light(scene.bounds, cam));
  w.view = view_of(w.prep);
  gpu::FrameParams& fp = w.fp;
  fp.width = width;
  fp.height = height;
  fp.spp = 1;
  fp.tile_pixels = width * height;
  fp.light_count = std::uint32_t(w.prep.lights.size());
  fp.triangle_count = std::uint32_t(w.prep.triangles.size());
  fp.node_count = std::uint32_t(w.prep.nodes.size());
  fp.flags = (w.prep.uses_bvh ? gpu::RAIO_FLAG_USE_BVH : 0u) |
             (w.prep.normals.empty() ? 0u : gpu::RAIO_FLAG_HAS_NORMALS);
  w.primary.resize(std::size_t(width) * height);
  for (std::uint32_t i = 0; i < width * height; ++i) w.primary[i] = gpu::raygen_item(fp, cam, i);
  std::vector<gpu::HitItem> hits(w.primary.size());
  batched(hits.size(), [&](std::size_t lo, std::size_t n) {
    cpu::intersect_batch(w.view, fp, w.primary.data() + lo, hits.data() + lo, n);
  });
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (hits[i].prim == gpu::RAIO_NO_HIT) continue;
    gpu::SurfacePoint s = gpu::surface_at(w.view, fp, w.primary[i], hits[i]);
    for (std::uint32_t l = 0; l < fp.light_count; ++l) {
      gpu::ShadowItem sh = gpu::shadow_item(w.view, w.primary[i], s, l);
      if (sh.tmax > 0.0f) w.shadow.push_back(sh);
    }
  }
}

struct Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  double build_ms = 0.0;
  explicit Embree(const PreparedScene& p) {
    device = rtcNewDevice(nullptr);
    if (!device) throw Error("embree", "rtcNewDevice failed");
    auto t0 = Clock::now();
    scene = rtcNewScene(device);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    std::size_t n = p.triangles.size();
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    for (std::size_t i = 0; i < n; ++i) {
      const gpu::Triangle& t = p.triangles[i];
      std::memcpy(v + 9 * i, &t.v0, 12);
      std::memcpy(v + 9 * i + 3, &t.v1, 12);
      std::memcpy(v + 9 * i + 6, &t.v2, 12);
      idx[3 * i] = unsigned(3 * i);
      idx[3 * i + 1] = unsigned(3 * i + 1);
      idx[3 * i + 2] = unsigned(3 * i + 2);
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(scene);
    build_ms = ms_since(t0);
  }
  ~Embree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

RTCRayHit embree_ray(const gpu::RayItem& r) {
  RTCRayHit rh{};
  rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
  rh.ray.dir_x = r.dir.x, rh.ray.dir_y = r.dir.y, rh.ray.dir_z = r.dir.z;
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = r.tmax;
  rh.ray.mask = ~0u;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  return rh;
}

void embree_intersect1(const Embree& e, const Workload& w, std::vector<unsigned>& prim) {
  batched(w.primary.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t i = lo; i < lo + n; ++i) {
      RTCRayHit rh = embree_ray(w.primary[i]);
      rtcIntersect1(e.scene, &ctx, &rh);
      prim[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? gpu::RAIO_NO_HIT : rh.hit.primID;
    }
  });
}

// Lane k of a 16-ray packet, the same fields for closest-hit and occlusion packets.
void set_lane(RTCRay16& r, int k, const glm::vec3& org, const glm::vec3& dir, float tmax) {
  r.org_x[k] = org.x, r.org_y[k] = org.y, r.org_z[k] = org.z;
  r.dir_x[k] = dir.x, r.dir_y[k] = dir.y, r.dir_z[k] = dir.z;
  r.tnear[k] = 0.0f, r.tfar[k] = tmax, r.mask[k] = ~0u, r.time[k] = 0.0f, r.flags[k] = 0;
}

void embree_intersect16(const Embree& e, const Workload& w, std::vector<unsigned>& prim) {
  batched(w.primary.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t p = lo; p < lo + n; p += 16) {
      alignas(64) RTCRayHit16 rh;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) {
        std::size_t i = p + k;
        valid[k] = i < lo + n ? -1 : 0;
        const gpu::RayItem& r = w.primary[std::min(i, lo + n - 1)];
        set_lane(rh.ray, k, r.origin, r.dir, r.tmax);
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, e.scene, &ctx, &rh);
      for (int k = 0; k < 16 && p + k < lo + n; ++k)
        prim[p + k] = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? gpu::RAIO_NO_HIT : rh.hit.primID[k];
    }
  });
}

void embree_occluded1(const Embree& e, const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t i = lo; i < lo + n; ++i) {
      const gpu::ShadowItem& s = w.shadow[i];
      RTCRay r{};
      r.org_x = s.origin.x, r.org_y = s.origin.y, r.org_z = s.origin.z;
      r.dir_x = s.dir.x, r.dir_y = s.dir.y, r.dir_z = s.dir.z;
      r.tnear = 0.0f, r.tfar = s.tmax, r.mask = ~0u;
      rtcOccluded1(e.scene, &ctx, &r);
      occ[i] = r.tfar < 0.0f ? 1 : 0;  // Embree sets tfar to -inf when blocked
    }
  });
}

void embree_occluded16(const Embree& e, const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t p = lo; p < lo + n; p += 16) {
      alignas(64) RTCRay16 r;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) {
        std::size_t i = p + k;
        valid[k] = i < lo + n ? -1 : 0;
        const gpu::ShadowItem& s = w.shadow[std::min(i, lo + n - 1)];
        set_lane(r, k, s.origin, s.dir, s.tmax);
      }
      rtcOccluded16(valid, e.scene, &ctx, &r);
      for (int k = 0; k < 16 && p + k < lo + n; ++k) occ[p + k] = r.tfar[k] < 0.0f ? 1 : 0;
    }
  });
}

void raio_intersect(const Workload& w, std::vector<gpu::HitItem>& hits) {
  batched(w.primary.size(), [&](std::size_t lo, std::size_t n) {
    cpu::intersect_batch(w.accel, w.view, w.fp, w.primary.data() + lo, hits.data() + lo, n);
  });
}

void raio_occluded(const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    cpu::occluded_batch(w.accel, w.view, w.fp, w.shadow.data() + lo, occ.data() + lo, n);
  });
}

int bench_scene(const std::string& spec, std::uint32_t width, std::uint32_t height, int reps) {
  Scene scene = load_scene_spec(spec);
  Workload w;
  w.prep = prepare_scene(scene, Accel::bvh);
  auto t0 = Clock::now();
  w.accel = cpu::build_cpu_accel(w.prep);
  double accel_ms = ms_since(t0);
  make_rays(scene, w, width, height);
  Embree e(w.prep);
  std::size_t tris = w.prep.triangles.size();
  double bytes = double(w.prep.triangles.size() * sizeof(gpu::Triangle) +
                        w.prep.nodes.size() * sizeof(gpu::BvhNode) + w.accel.bytes());
  std::printf("\n== %s: %zu triangles, %ux%u, %zu primary + %zu shadow rays\n", spec.c_str(), tris, width,
              height, w.primary.size(), w.shadow.size());
  std::printf("build: raio BVH %.1f ms (+ cpu layout %.1f ms), %u nodes, %u leaves, depth %u, SAH %.1f; "
              "embree %.1f ms; ratio raio/embree %.2f; raio %.1f bytes/triangle (triangles+nodes+cpu layout)\n",
              w.prep.bvh.build_ms, accel_ms, w.prep.bvh.nodes, w.prep.bvh.leaves, w.prep.bvh.depth,
              w.prep.bvh.sah_cost, e.build_ms, (w.prep.bvh.build_ms + accel_ms) / e.build_ms, bytes / double(tris));

  std::vector<gpu::HitItem> hits(w.primary.size());
  std::vector<unsigned> e1(w.primary.size()), e16(w.primary.size());
  std::vector<std::uint8_t> ro(w.shadow.size()), eo1(w.shadow.size()), eo16(w.shadow.size());
  for (int threads : g_threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    std::vector<double> t_raio, t_e1, t_e16, s_raio, s_e1, s_e16;
    for (int r = 0; r < reps + 1; ++r) {  // the first round warms caches and is dropped
      auto time = [&](auto f, std::vector<double>& out) {
        auto s = Clock::now();
        f();
        if (r > 0) out.push_back(ms_since(s));
      };
      bool raio = g_only != "embree", emb = g_only != "raio";
      if (raio) time([&] { raio_intersect(w, hits); }, t_raio);
      if (emb) time([&] { embree_intersect1(e, w, e1); }, t_e1);
      if (emb) time([&] { embree_intersect16(e, w, e16); }, t_e16);
      if (raio) time([&] { raio_occluded(w, ro); }, s_raio);
      if (emb) time([&] { embree_occluded1(e, w, eo1); }, s_e1);
      if (emb) time([&] { embree_occluded16(e, w, eo16); }, s_e16);
      for (auto* v : {&t_raio, &t_e1, &t_e16, &s_raio, &s_e1, &s_e16})
        if (v->empty()) v->push_back(1.0);
    }
    auto mrays = [](std::size_t n, double ms) { return double(n) / ms / 1000.0; };
    double pr = median(t_raio), p1 = median(t_e1), p16 = median(t_e16);
    double sr = median(s_raio), s1 = median(s_e1), s16 = median(s_e16);
    std::printf("%d thread%s primary: raio %.2f Mrays/s, embree rtcIntersect1 %.2f, rtcIntersect16 coherent %.2f;"
                " raio/embree1 %.2fx, raio/embree16 %.2fx\n",
                threads, threads > 1 ? "s" : " ", mrays(hits.size(), pr), mrays(hits.size(), p1),
                mrays(hits.size(), p16), p1 / pr, p16 / pr);
    std::printf("%d thread%s shadow:  raio %.2f Mrays/s, embree rtcOccluded1  %.2f, rtcOccluded16  coherent %.2f;"
                " raio/embree1 %.2fx, raio/embree16 %.2fx\n",
                threads, threads > 1 ? "s" : " ", mrays(ro.size(), sr), mrays(ro.size(), s1), mrays(ro.size(), s16),
                s1 / sr, s16 / sr);
  }
  std::size_t dh = 0, d16 = 0, ds = 0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    dh += hits[i].prim != e1[i];
    d16 += e1[i] != e16[i];
  }
  for (std::size_t i = 0; i < ro.size(); ++i) ds += ro[i] != eo1[i];
  std::printf("disagreement: primary hit triangle %.4f%% (embree1 vs embree16 %.4f%%), occlusion %.4f%%\n",
              100.0 * double(dh) / double(hits.size()), 100.0 * double(d16) / double(hits.size()),
              ro.empty() ? 0.0 : 100.0 * double(ds) / double(ro.size()));
  return 0;
}

// Frame time (BVH: build included) of list vs BVH on one thread, primary + shadow rays, on
// paper:f9 and on the first n triangles of a tessellated sphere (auto-framed), growing n.
void crossover(std::uint32_t side) {
  std::printf("scene                 triangles  list_ms  bvh_ms(build+trace)  bvh_build_ms\n");
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
  Scene sphere = load_scene_spec("gen:sphere:4096");
  auto run = [&](const std::string& name, const Scene& scene) {
    double best[2] = {1e30, 1e30}, build = 0;
    for (int rep = 0; rep < 5; ++rep)
      for (Accel a : {Accel::list, Accel::bvh}) {
        auto t0 = Clock::now();
        Workload w;
        w.prep = prepare_scene(scene, a);
        make_rays(scene, w, side, side);  // traces the primary rays once
        std::vector<std::uint8_t> occ(w.shadow.size());
        cpu::occluded_batch(w.view, w.fp, w.shadow.data(), occ.data(), occ.size());
        double ms = ms_since(t0);
        int k = a == Accel::bvh;
        best[k] = std::min(best[k], ms);
        if (k) build = w.prep.bvh.build_ms;
      }
    std::printf("%-20s  %9zu  %7.2f  %19.2f  %12.3f\n", name.c_str(), scene.triangles.size(), best[0], best[1],
                build);
  };
  run("paper:f9", load_scene_spec("paper:f9"));
  for (std::uint32_t n : {1u, 2u, 4u, 6u, 8u, 12u, 16u, 24u, 32u, 64u, 128u}) {
    Scene s = sphere;
    s.triangles.resize(n);
    s.cameras.clear();
    s.bounds = Bounds{};
    for (const auto& t : s.triangles) {
      s.bounds.extend(t.v0);
      s.bounds.extend(t.v1);
      s.bounds.extend(t.v2);
    }
    run("sphere prefix", s);
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::uint32_t width = 1024, height = 1024;
    int reps = 5;
    std::vector<std::string> scenes;
    bool cross = false;
    for (int i = 1; i < argc; ++i) {
      std::string a = argv[i];
      auto next = [&] {
        if (i + 1 >= argc) throw Error(a, "needs a value");
        return std::string(argv[++i]);
      };
      if (a == "--width") width = std::uint32_t(std::stoul(next()));
      else if (a == "--height") height = std::uint32_t(std::stoul(next()));
      else if (a == "--reps") reps = std::max(1, std::stoi(next()));
      else if (a == "--crossover") cross = true;
      else if (a == "--only") g_only = next();
      else if (a == "--threads") g_threads = {std::stoi(next())};
      else if (a == "--help") {
        std::printf("bench_embree [--width W] [--height H] [--reps R] [--threads N] [--only raio|embree] SCENE... | --crossover\n");
        return 0;
      } else scenes.push_back(a);
    }
    if (cross) {
      crossover(std::min(width, 256u));
      return 0;
    }
    if (scenes.empty()) scenes = {"paper:f9", "gen:sphere:100000", "gen:sphere:1000000"};
    for (const auto& s : scenes) bench_scene(s, width, height, reps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_embree: %s\n", e.what());
    return 1;
  }
  return 0;
}
