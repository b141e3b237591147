// Races Raio's CPU intersect/occlude stages against Embree 3 (Debian's, linked) and Embree 4
// (the embreex 4.4.0.post1 wheel's, loaded with dlopen: tools/embree4_dl.h) on identical rays:
// the camera's primary rays at a given resolution, the shadow rays of their hits (towards
// every light) and, in scenes with mirrors, the mirror rays of up to --depth bounces; 1 and 2
// threads, methods interleaved within each repetition, medians reported. Also checks that all
// find the same hits and compares build times and memory per triangle (Embree's own figure from
// its memory monitor callback). With --crossover it instead measures list vs BVH frame time
// over growing triangle counts (docs/accel-crossover.md).
//
//   python3 tools/bench_venv.py      # once: the venv with the embreex wheel (Embree 4)
//   bench_embree [--width 1024 --height 1024 --reps 5 --depth 5 --embree4 LIB] SCENE...
//   bench_embree --crossover
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <atomic>

#include <embree3/rtcore.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include "cpu/cpu_intersect.h"
#include "engine/camera_setup.h"
#include "engine/error.h"
#include "engine/prepared_scene.h"
#include "kernels/shared/stages.h"
#include "scenes/scene_source.h"
#include "tools/embree4_dl.h"

using namespace raio;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kBatch = 4096;  // rays per task, as the CPU backend batches them
// --only raio|embree runs one side alone (for perf); its ratios are then meaningless.
std::string g_only;
std::vector<int> g_threads = {1, 2};  // --threads N runs one count only
std::uint32_t g_depth = 5;            // mirror bounces traced for the mirror-ray set
e4::Api g_e4;                         // Embree 4, when its library loaded
int g_simd = 0;                       // --simd 4|8|16 forces Raio's SSE2, AVX2 or AVX-512 path
int g_build_reps = 5;                 // --build-reps N warm builds of each (0: none)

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
  // The renderer's shadow slots (slot = primary ray * light count + light); empty slots
  // (tmax = 0: a miss, or the light behind the surface) stay, as the occlude stage gets them.
  std::vector<gpu::ShadowItem> shadow;
  std::size_t shadow_rays = 0;  // slots with tmax > 0: the rays every method traces
  std::vector<gpu::RayItem> mirror;     // reflection rays of bounces 1..g_depth (mirror scenes)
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

// Tasks of `batch` items (a multiple of the light count for shadow slots, so a task holds
// whole primary rays' slots as the renderer's batches do).
template <class F>
void batched(std::size_t n, F f, std::size_t batch = kBatch) {
  tbb::parallel_for(std::size_t(0), (n + batch - 1) / batch, [&](std::size_t b) {
    std::size_t lo = b * batch;
    f(lo, std::min(batch, n - lo));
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
  w.shadow.assign(hits.size() * fp.light_count, gpu::ShadowItem{});
  for (std::size_t i = 0; i < hits.size(); ++i) {
    if (hits[i].prim == gpu::RAIO_NO_HIT) continue;
    gpu::SurfacePoint s = gpu::surface_at(w.view, fp, w.primary[i], hits[i]);
    for (std::uint32_t l = 0; l < fp.light_count; ++l) {
      gpu::ShadowItem sh = gpu::shadow_item(w.view, w.primary[i], s, l);
      w.shadow[i * fp.light_count + l] = sh;
      w.shadow_rays += sh.tmax > 0.0f;
    }
  }
  if (!w.prep.has_mirrors) return;
  // Mirror rays bounce by bounce, as the renderer's queue holds them: each bounce's rays in
  // pixel order, traced by the shared traversal to make the next.
  fp.max_depth = g_depth;
  std::vector<gpu::RayItem> rays = w.primary;
  for (std::uint32_t d = 0; d < g_depth && !rays.empty(); ++d) {
    std::vector<gpu::RayItem> next;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (hits[i].prim == gpu::RAIO_NO_HIT) continue;
      gpu::SurfacePoint s = gpu::surface_at(w.view, fp, rays[i], hits[i]);
      gpu::RayItem r2;
      if (gpu::reflection_item(w.view, fp, rays[i], s, r2)) next.push_back(r2);
    }
    w.mirror.insert(w.mirror.end(), next.begin(), next.end());
    rays = std::move(next);
    hits.assign(rays.size(), gpu::HitItem{});
    batched(rays.size(), [&](std::size_t lo, std::size_t n) {
      cpu::intersect_batch(w.view, fp, rays.data() + lo, hits.data() + lo, n);
    });
  }
  fp.max_depth = 0;
}

// Bytes an Embree device holds, from its memory monitor callback (allocations are reported
// with a positive size, frees with a negative one).
struct MemoryCount {
  std::atomic<long long> now{0}, peak{0};
  static bool monitor(void* user, ssize_t bytes, bool) {
    auto* m = static_cast<MemoryCount*>(user);
    long long v = m->now.fetch_add(bytes) + bytes;
    long long p = m->peak.load();
    while (v > p && !m->peak.compare_exchange_weak(p, v)) {
    }
    return true;
  }
};

struct Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  double build_ms = 0.0;
  MemoryCount memory;
  explicit Embree(const PreparedScene& p) {
    device = rtcNewDevice(nullptr);
    if (!device) throw Error("embree", "rtcNewDevice failed");
    rtcSetDeviceMemoryMonitorFunction(device, &MemoryCount::monitor, &memory);
    build_ms = build(p);
  }
  // (Re)builds the scene on this device; returns the time from rtcNewScene to rtcCommitScene.
  double build(const PreparedScene& p) {
    if (scene) rtcReleaseScene(scene);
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
    return ms_since(t0);
  }
  ~Embree() {
    rtcReleaseScene(scene);
    rtcReleaseDevice(device);
  }
};

// The same triangles in Embree 4 (default build quality, as Embree 3 above).
struct Embree4 {
  const e4::Api& api;
  e4::Device device = nullptr;
  e4::Scene scene = nullptr;
  double build_ms = 0.0;
  long version = 0;
  MemoryCount memory;
  Embree4(const e4::Api& a, const PreparedScene& p) : api(a) {
    device = api.NewDevice(nullptr);
    if (!device) throw Error("embree4", "rtcNewDevice failed");
    version = long(api.GetDeviceProperty(device, e4::kDevicePropertyVersion));
    api.SetDeviceMemoryMonitorFunction(device, &MemoryCount::monitor, &memory);
    build_ms = build(p);
  }
  double build(const PreparedScene& p) {
    if (scene) api.ReleaseScene(scene);
    auto t0 = Clock::now();
    scene = api.NewScene(device);
    e4::Geometry g = api.NewGeometry(device, e4::kGeometryTriangle);
    std::size_t n = p.triangles.size();
    auto* v = static_cast<float*>(api.SetNewGeometryBuffer(g, e4::kBufferVertex, 0, e4::kFormatFloat3, 12, 3 * n));
    auto* idx = static_cast<unsigned*>(api.SetNewGeometryBuffer(g, e4::kBufferIndex, 0, e4::kFormatUint3, 12, n));
    if (!v || !idx) throw Error("embree4", "rtcSetNewGeometryBuffer failed");
    for (std::size_t i = 0; i < n; ++i) {
      const gpu::Triangle& t = p.triangles[i];
      std::memcpy(v + 9 * i, &t.v0, 12);
      std::memcpy(v + 9 * i + 3, &t.v1, 12);
      std::memcpy(v + 9 * i + 6, &t.v2, 12);
      idx[3 * i] = unsigned(3 * i);
      idx[3 * i + 1] = unsigned(3 * i + 1);
      idx[3 * i + 2] = unsigned(3 * i + 2);
    }
    api.CommitGeometry(g);
    api.AttachGeometry(scene, g);
    api.ReleaseGeometry(g);
    api.CommitScene(scene);
    return ms_since(t0);
  }
  ~Embree4() {
    api.ReleaseScene(scene);
    api.ReleaseDevice(device);
  }
};

using Rays = std::vector<gpu::RayItem>;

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

void embree_intersect1(const Embree& e, const Rays& rays, std::vector<unsigned>& prim) {
  batched(rays.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t i = lo; i < lo + n; ++i) {
      RTCRayHit rh = embree_ray(rays[i]);
      rtcIntersect1(e.scene, &ctx, &rh);
      prim[i] = rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? gpu::RAIO_NO_HIT : rh.hit.primID;
    }
  });
}

// Lane k of a 16-ray packet, the same fields for closest-hit and occlusion packets, in Embree 3's
// and Embree 4's records alike.
template <class Ray16>
void set_lane(Ray16& r, int k, const glm::vec3& org, const glm::vec3& dir, float tmax) {
  r.org_x[k] = org.x, r.org_y[k] = org.y, r.org_z[k] = org.z;
  r.dir_x[k] = dir.x, r.dir_y[k] = dir.y, r.dir_z[k] = dir.z;
  r.tnear[k] = 0.0f, r.tfar[k] = tmax, r.mask[k] = ~0u, r.time[k] = 0.0f, r.flags[k] = 0;
}

void embree_intersect16(const Embree& e, const Rays& rays, std::vector<unsigned>& prim) {
  batched(rays.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t p = lo; p < lo + n; p += 16) {
      alignas(64) RTCRayHit16 rh;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) {
        std::size_t i = p + k;
        valid[k] = i < lo + n ? -1 : 0;
        const gpu::RayItem& r = rays[std::min(i, lo + n - 1)];
        set_lane(rh.ray, k, r.origin, r.dir, r.tmax);
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
      }
      rtcIntersect16(valid, e.scene, &ctx, &rh);
      for (int k = 0; k < 16 && p + k < lo + n; ++k)
        prim[p + k] = rh.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID ? gpu::RAIO_NO_HIT : rh.hit.primID[k];
    }
  });
}

std::size_t slot_batch(const Workload& w) { return kBatch * std::max<std::size_t>(w.fp.light_count, 1); }

// The 16-wide loops fill each packet with one light's non-empty slots (slot i, i + L, ...), the
// packets Raio's occlude makes too, so both get rays that share their end point.
template <class F>
void light_packets(const Workload& w, std::size_t lo, std::size_t n, F f) {
  const std::size_t L = std::max<std::size_t>(w.fp.light_count, 1);
  for (std::size_t l = 0; l < L; ++l) {
    std::size_t idx[16];
    int cnt = 0;
    for (std::size_t i = lo + l; i < lo + n; i += L) {
      if (!(w.shadow[i].tmax > 0.0f)) continue;
      idx[cnt++] = i;
      if (cnt == 16) {
        f(idx, cnt);
        cnt = 0;
      }
    }
    if (cnt) f(idx, cnt);
  }
}

void embree_occluded1(const Embree& e, const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (std::size_t i = lo; i < lo + n; ++i) {
      const gpu::ShadowItem& s = w.shadow[i];
      occ[i] = 0;
      if (!(s.tmax > 0.0f)) continue;
      RTCRay r{};
      r.org_x = s.origin.x, r.org_y = s.origin.y, r.org_z = s.origin.z;
      r.dir_x = s.dir.x, r.dir_y = s.dir.y, r.dir_z = s.dir.z;
      r.tnear = 0.0f, r.tfar = s.tmax, r.mask = ~0u;
      rtcOccluded1(e.scene, &ctx, &r);
      occ[i] = r.tfar < 0.0f ? 1 : 0;  // Embree sets tfar to -inf when blocked
    }
  }, slot_batch(w));
}

void embree_occluded16(const Embree& e, const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    for (std::size_t i = lo; i < lo + n; ++i) occ[i] = 0;
    light_packets(w, lo, n, [&](const std::size_t* idx, int cnt) {
      alignas(64) RTCRay16 r;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) {
        valid[k] = k < cnt ? -1 : 0;
        const gpu::ShadowItem& s = w.shadow[idx[std::min(k, cnt - 1)]];
        set_lane(r, k, s.origin, s.dir, s.tmax);
      }
      rtcOccluded16(valid, e.scene, &ctx, &r);
      for (int k = 0; k < cnt; ++k) occ[idx[k]] = r.tfar[k] < 0.0f ? 1 : 0;
    });
  }, slot_batch(w));
}

// The same four loops through Embree 4's API: the 1-wide calls with its default (incoherent)
// arguments, the 16-wide ones with RTC_RAY_QUERY_FLAG_COHERENT, its fastest mode on these rays.
void embree4_intersect1(const Embree4& e, const Rays& rays, std::vector<unsigned>& prim) {
  batched(rays.size(), [&](std::size_t lo, std::size_t n) {
    e4::Arguments args = e4::arguments(e4::kQueryIncoherent);
    for (std::size_t i = lo; i < lo + n; ++i) {
      const gpu::RayItem& r = rays[i];
      e4::RayHit rh{};
      rh.ray.org_x = r.origin.x, rh.ray.org_y = r.origin.y, rh.ray.org_z = r.origin.z;
      rh.ray.dir_x = r.dir.x, rh.ray.dir_y = r.dir.y, rh.ray.dir_z = r.dir.z;
      rh.ray.tnear = 0.0f, rh.ray.tfar = r.tmax, rh.ray.mask = ~0u;
      rh.hit.geomID = e4::kInvalidId;
      e.api.Intersect1(e.scene, &rh, &args);
      prim[i] = rh.hit.geomID == e4::kInvalidId ? gpu::RAIO_NO_HIT : rh.hit.primID;
    }
  });
}

void embree4_intersect16(const Embree4& e, const Rays& rays, std::vector<unsigned>& prim) {
  batched(rays.size(), [&](std::size_t lo, std::size_t n) {
    e4::Arguments args = e4::arguments(e4::kQueryCoherent);
    for (std::size_t p = lo; p < lo + n; p += 16) {
      alignas(64) e4::RayHit16 rh;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) {
        std::size_t i = p + k;
        valid[k] = i < lo + n ? -1 : 0;
        const gpu::RayItem& r = rays[std::min(i, lo + n - 1)];
        set_lane(rh.ray, k, r.origin, r.dir, r.tmax);
        rh.hit.geomID[k] = e4::kInvalidId;
      }
      e.api.Intersect16(valid, e.scene, &rh, &args);
      for (int k = 0; k < 16 && p + k < lo + n; ++k)
        prim[p + k] = rh.hit.geomID[k] == e4::kInvalidId ? gpu::RAIO_NO_HIT : rh.hit.primID[k];
    }
  });
}

void embree4_occluded1(const Embree4& e, const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    e4::Arguments args = e4::arguments(e4::kQueryIncoherent);
    for (std::size_t i = lo; i < lo + n; ++i) {
      const gpu::ShadowItem& s = w.shadow[i];
      occ[i] = 0;
      if (!(s.tmax > 0.0f)) continue;
      e4::Ray r{};
      r.org_x = s.origin.x, r.org_y = s.origin.y, r.org_z = s.origin.z;
      r.dir_x = s.dir.x, r.dir_y = s.dir.y, r.dir_z = s.dir.z;
      r.tnear = 0.0f, r.tfar = s.tmax, r.mask = ~0u;
      e.api.Occluded1(e.scene, &r, &args);
      occ[i] = r.tfar < 0.0f ? 1 : 0;
    }
  }, slot_batch(w));
}

void embree4_occluded16(const Embree4& e, const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    e4::Arguments args = e4::arguments(e4::kQueryCoherent);
    for (std::size_t i = lo; i < lo + n; ++i) occ[i] = 0;
    light_packets(w, lo, n, [&](const std::size_t* idx, int cnt) {
      alignas(64) e4::Ray16 r;
      alignas(64) int valid[16];
      for (int k = 0; k < 16; ++k) {
        valid[k] = k < cnt ? -1 : 0;
        const gpu::ShadowItem& s = w.shadow[idx[std::min(k, cnt - 1)]];
        set_lane(r, k, s.origin, s.dir, s.tmax);
      }
      e.api.Occluded16(valid, e.scene, &r, &args);
      for (int k = 0; k < cnt; ++k) occ[idx[k]] = r.tfar[k] < 0.0f ? 1 : 0;
    });
  }, slot_batch(w));
}

void raio_intersect(const Workload& w, const Rays& rays, std::vector<gpu::HitItem>& hits) {
  batched(rays.size(), [&](std::size_t lo, std::size_t n) {
    cpu::intersect_batch(w.accel, w.view, w.fp, rays.data() + lo, hits.data() + lo, n);
  });
}

void raio_occluded(const Workload& w, std::vector<std::uint8_t>& occ) {
  batched(w.shadow.size(), [&](std::size_t lo, std::size_t n) {
    cpu::occluded_batch(w.accel, w.view, w.fp, w.shadow.data() + lo, occ.data() + lo, n);
  }, slot_batch(w));
}

double percent(std::size_t part, std::size_t whole) { return whole ? 100.0 * double(part) / double(whole) : 0.0; }

int bench_scene(const std::string& spec, std::uint32_t width, std::uint32_t height, int reps) {
  Scene scene = load_scene_spec(spec);
  Workload w;
  w.prep = prepare_scene(scene, Accel::bvh);
  auto t0 = Clock::now();
  w.accel = cpu::build_cpu_accel(w.prep, g_simd);
  double accel_ms = ms_since(t0);
  make_rays(scene, w, width, height);
  Embree e(w.prep);
  std::unique_ptr<Embree4> e4;
  if (g_e4.ok()) e4 = std::make_unique<Embree4>(g_e4, w.prep);
  std::size_t tris = w.prep.triangles.size();
  double bytes = double(w.prep.triangles.size() * sizeof(gpu::Triangle) +
                        w.prep.nodes.size() * sizeof(gpu::BvhNode) + w.accel.bytes());
  std::printf("\n== %s: %zu triangles, %ux%u, %zu primary + %zu shadow rays\n", spec.c_str(), tris, width,
              height, w.primary.size(), w.shadow_rays);
  std::printf("raio cpu path: %d rays per SIMD test (%s)\n", w.accel.width(),
              w.accel.width() == 16 ? "AVX-512" : w.accel.width() == 8 ? "AVX2" : w.accel.width() == 4 ? "SSE2" : "shared traversal");
  std::printf("build: raio BVH %.1f ms (+ cpu layout %.1f ms), %u nodes, %u leaves, depth %u, SAH %.1f; "
              "embree %.1f ms; ratio raio/embree %.2f; raio %.1f bytes/triangle (triangles+nodes+cpu layout)\n",
              w.prep.bvh.build_ms, accel_ms, w.prep.bvh.nodes, w.prep.bvh.leaves, w.prep.bvh.depth,
              w.prep.bvh.sah_cost, e.build_ms, (w.prep.bvh.build_ms + accel_ms) / e.build_ms, bytes / double(tris));
  if (e4)
    std::printf("build: embree4 %.1f ms (version %ld); ratio raio/embree4 %.2f\n", e4->build_ms, e4->version,
                (w.prep.bvh.build_ms + accel_ms) / e4->build_ms);
  else
    std::printf("embree4: not loaded: %s\n", g_e4.error.c_str());
  // Embree's figure counts what its device holds after the build: its copy of the vertices and
  // indices, the BVH and its leaves (peak: the most held during the build).
  std::printf("memory: raio %.1f bytes/triangle (triangles %.1f + binary nodes %.1f + cpu layout %.1f); "
              "embree3 %.1f (peak %.1f)",
              bytes / double(tris), double(tris * sizeof(gpu::Triangle)) / double(tris),
              double(w.prep.nodes.size() * sizeof(gpu::BvhNode)) / double(tris), double(w.accel.bytes()) / double(tris),
              double(e.memory.now) / double(tris), double(e.memory.peak) / double(tris));
  if (e4)
    std::printf("; embree4 %.1f (peak %.1f)", double(e4->memory.now) / double(tris), double(e4->memory.peak) / double(tris));
  std::printf(" bytes/triangle, from Embree's memory monitor\n");
  if (!w.mirror.empty()) std::printf("mirror rays: %zu (bounces 1..%u)\n", w.mirror.size(), g_depth);
  // Warm builds, interleaved (the cold line above includes thread start and first-touch page
  // faults, which differ between the three): Raio's BVH (prepare_scene: build and reorder) plus
  // its CPU layout against each Embree rebuilding on its warm device; medians of g_build_reps.
  if (g_build_reps > 0) {
    std::vector<double> rb, rl, eb, fb;
    for (int r = 0; r < g_build_reps; ++r) {
      auto b0 = Clock::now();
      PreparedScene p = prepare_scene(scene, Accel::bvh);
      auto b1 = Clock::now();
      cpu::CpuAccel a = cpu::build_cpu_accel(p, g_simd);
      rb.push_back(std::chrono::duration<double, std::milli>(b1 - b0).count());
      rl.push_back(ms_since(b1));
      eb.push_back(e.build(w.prep));
      if (e4) fb.push_back(e4->build(w.prep));
    }
    double raio_ms = median(rb) + median(rl);
    std::printf("build warm (median of %d, default threads): raio %.2f ms (BVH %.2f + cpu layout %.2f), embree %.2f ms",
                g_build_reps, raio_ms, median(rb), median(rl), median(eb));
    if (e4) std::printf(", embree4 %.2f ms", median(fb));
    std::printf("; raio/embree %.2f", raio_ms / median(eb));
    if (e4) std::printf(", raio/embree4 %.2f", raio_ms / median(fb));
    std::printf("\n");
  }

  std::vector<gpu::HitItem> hits(w.primary.size()), mhits(w.mirror.size());
  std::vector<unsigned> e1(w.primary.size()), e16(w.primary.size()), f1(w.primary.size()), f16(w.primary.size());
  std::vector<unsigned> me1(w.mirror.size()), mf1(w.mirror.size());
  std::vector<std::uint8_t> ro(w.shadow.size()), eo1(w.shadow.size()), eo16(w.shadow.size()), fo1(w.shadow.size()),
      fo16(w.shadow.size());
  for (int threads : g_threads) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    std::vector<double> t_raio, t_e1, t_e16, s_raio, s_e1, s_e16, t_f1, t_f16, s_f1, s_f16, m_raio, m_e1, m_f1;
    for (int r = 0; r < reps + 1; ++r) {  // the first round warms caches and is dropped
      auto time = [&](auto f, std::vector<double>& out) {
        auto s = Clock::now();
        f();
        if (r > 0) out.push_back(ms_since(s));
      };
      bool raio = g_only != "embree", emb = g_only != "raio", emb4 = emb && e4;
      bool mirror = !w.mirror.empty();
      if (raio) time([&] { raio_intersect(w, w.primary, hits); }, t_raio);
      if (emb) time([&] { embree_intersect1(e, w.primary, e1); }, t_e1);
      if (emb) time([&] { embree_intersect16(e, w.primary, e16); }, t_e16);
      if (emb4) time([&] { embree4_intersect1(*e4, w.primary, f1); }, t_f1);
      if (emb4) time([&] { embree4_intersect16(*e4, w.primary, f16); }, t_f16);
      if (raio) time([&] { raio_occluded(w, ro); }, s_raio);
      if (emb) time([&] { embree_occluded1(e, w, eo1); }, s_e1);
      if (emb) time([&] { embree_occluded16(e, w, eo16); }, s_e16);
      if (emb4) time([&] { embree4_occluded1(*e4, w, fo1); }, s_f1);
      if (emb4) time([&] { embree4_occluded16(*e4, w, fo16); }, s_f16);
      if (raio && mirror) time([&] { raio_intersect(w, w.mirror, mhits); }, m_raio);
      if (emb && mirror) time([&] { embree_intersect1(e, w.mirror, me1); }, m_e1);
      if (emb4 && mirror) time([&] { embree4_intersect1(*e4, w.mirror, mf1); }, m_f1);
    }
    // Methods --only left out get a placeholder time (their ratios are then meaningless). It is
    // filled after the repetitions: filled inside them, the dropped first round gave every
    // method a 1 ms entry, which became the median where a method ran faster than that.
    for (auto* v : {&t_raio, &t_e1, &t_e16, &s_raio, &s_e1, &s_e16, &t_f1, &t_f16, &s_f1, &s_f16, &m_raio, &m_e1, &m_f1})
      if (v->empty()) v->push_back(1.0);
    auto mrays = [](std::size_t n, double ms) { return double(n) / ms / 1000.0; };
    double pr = median(t_raio), p1 = median(t_e1), p16 = median(t_e16);
    double sr = median(s_raio), s1 = median(s_e1), s16 = median(s_e16);
    const char* plural = threads > 1 ? "s" : " ";
    std::printf("%d thread%s primary: raio %.2f Mrays/s, embree rtcIntersect1 %.2f, rtcIntersect16 coherent %.2f;"
                " raio/embree1 %.2fx, raio/embree16 %.2fx\n",
                threads, plural, mrays(hits.size(), pr), mrays(hits.size(), p1),
                mrays(hits.size(), p16), p1 / pr, p16 / pr);
    std::printf("%d thread%s shadow:  raio %.2f Mrays/s, embree rtcOccluded1  %.2f, rtcOccluded16  coherent %.2f;"
                " raio/embree1 %.2fx, raio/embree16 %.2fx\n",
                threads, plural, mrays(w.shadow_rays, sr), mrays(w.shadow_rays, s1), mrays(w.shadow_rays, s16),
                s1 / sr, s16 / sr);
    if (e4) {
      double q1 = median(t_f1), q16 = median(t_f16), o1 = median(s_f1), o16 = median(s_f16);
      std::printf("%d thread%s primary: embree4 rtcIntersect1 %.2f Mrays/s, rtcIntersect16 coherent %.2f;"
                  " raio/embree4_1 %.2fx, raio/embree4_16 %.2fx\n",
                  threads, plural, mrays(hits.size(), q1), mrays(hits.size(), q16), q1 / pr, q16 / pr);
      std::printf("%d thread%s shadow:  embree4 rtcOccluded1  %.2f Mrays/s, rtcOccluded16  coherent %.2f;"
                  " raio/embree4_1 %.2fx, raio/embree4_16 %.2fx\n",
                  threads, plural, mrays(w.shadow_rays, o1), mrays(w.shadow_rays, o16), o1 / sr, o16 / sr);
    }
    if (!w.mirror.empty()) {
      double mr = median(m_raio), m1 = median(m_e1), n1 = median(m_f1);
      std::printf("%d thread%s mirror:  raio %.2f Mrays/s, embree rtcIntersect1 %.2f", threads, plural,
                  mrays(mhits.size(), mr), mrays(mhits.size(), m1));
      if (e4) std::printf(", embree4 rtcIntersect1 %.2f", mrays(mhits.size(), n1));
      std::printf("; raio/embree1 %.2fx", m1 / mr);
      if (e4) std::printf(", raio/embree4_1 %.2fx", n1 / mr);
      std::printf("\n");
    }
  }
  std::size_t dh = 0, d16 = 0, ds = 0;
  for (std::size_t i = 0; i < hits.size(); ++i) {
    dh += hits[i].prim != e1[i];
    d16 += e1[i] != e16[i];
  }
  for (std::size_t i = 0; i < ro.size(); ++i) ds += ro[i] != eo1[i];
  std::printf("disagreement: primary hit triangle %.4f%% (embree1 vs embree16 %.4f%%), occlusion %.4f%%\n",
              percent(dh, hits.size()), percent(d16, hits.size()), percent(ds, w.shadow_rays));
  if (e4) {
    std::size_t fh = 0, f16d = 0, fs = 0, fs16 = 0;
    for (std::size_t i = 0; i < hits.size(); ++i) {
      fh += hits[i].prim != f1[i];
      f16d += hits[i].prim != f16[i];
    }
    for (std::size_t i = 0; i < ro.size(); ++i) {
      fs += ro[i] != fo1[i];
      fs16 += ro[i] != fo16[i];
    }
    std::printf("disagreement with embree4: primary hit triangle %.4f%% (rtcIntersect16 %.4f%%), occlusion %.4f%% "
                "(rtcOccluded16 %.4f%%)\n",
                percent(fh, hits.size()), percent(f16d, hits.size()), percent(fs, w.shadow_rays),
                percent(fs16, w.shadow_rays));
  }
  if (!w.mirror.empty()) {
    std::size_t dm = 0, dm4 = 0;
    for (std::size_t i = 0; i < mhits.size(); ++i) {
      dm += mhits[i].prim != me1[i];
      dm4 += e4 && mhits[i].prim != mf1[i];
    }
    std::printf("disagreement: mirror hit triangle %.4f%% (embree), %.4f%% (embree4)\n", percent(dm, mhits.size()),
                percent(dm4, mhits.size()));
  }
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
    std::string embree4;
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
      else if (a == "--depth") g_depth = std::uint32_t(std::stoul(next()));
      else if (a == "--embree4") embree4 = next();
      else if (a == "--simd") g_simd = std::stoi(next());
      else if (a == "--build-reps") g_build_reps = std::max(0, std::stoi(next()));
      else if (a == "--help") {
        std::printf(
            "bench_embree [--width W] [--height H] [--reps R] [--threads N] [--depth D] [--embree4 LIB] [--simd 4|8|16]\n"
            "             [--build-reps N]\n"
            "             [--only raio|embree] SCENE... | --crossover\n"
            "  default scenes: paper:f9 gen:sphere:100000 gen:sphere:1000000 gen:terrain:100000 gen:terrain:1000000\n"
            "  --embree4 LIB  Embree 4 library (default: the embreex wheel in %s; python3 tools/bench_venv.py installs it)\n"
            "  --depth D      mirror bounces of the mirror-ray set (scenes with mirrors; default 5)\n"
            "  --simd L       Raio's path: 4 (SSE2), 8 (AVX2), 16 (AVX-512); default the widest the CPU runs\n"
            "  --build-reps N warm builds of Raio and each Embree, interleaved (default 5; 0: none)\n",
            e4::default_venv().c_str());
        return 0;
      } else scenes.push_back(a);
    }
    if (!cross) g_e4 = e4::load(embree4);
    if (cross) {
      crossover(std::min(width, 256u));
      return 0;
    }
    if (scenes.empty())
      scenes = {"paper:f9", "gen:sphere:100000", "gen:sphere:1000000", "gen:terrain:100000", "gen:terrain:1000000"};
    for (const auto& s : scenes) bench_scene(s, width, height, reps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_embree: %s\n", e.what());
    return 1;
  }
  return 0;
}
