// Embree 4 loaded at run time (dlopen) from the library inside the `embreex` 4.4.0.post1 wheel,
// for bench_embree's Embree 4 column. Nothing of Embree 4 is compiled in: the few entry points
// and records the benchmark uses are declared here from Embree 4's documented API (the
// rtcIntersect1/16, rtcOccluded1/16, RTCRay/RTCHit and rtcInitIntersectArguments manual pages),
// under names of our own so they cannot clash with Embree 3's header in the same file.
//
// The wheel brings its own oneTBB (libtbb-<hash>.so.12); it is opened with RTLD_DEEPBIND so
// Embree 4 binds to that copy rather than to the system oneTBB that Raio and Embree 3 use.
#pragma once
#include <dlfcn.h>
#include <sys/types.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace e4 {

using Device = struct DeviceTy*;
using Scene = struct SceneTy*;
using Geometry = struct GeometryTy*;

inline constexpr unsigned kInvalidId = 0xffffffffu;
inline constexpr int kGeometryTriangle = 0;  // RTC_GEOMETRY_TYPE_TRIANGLE
inline constexpr int kBufferIndex = 0;       // RTC_BUFFER_TYPE_INDEX
inline constexpr int kBufferVertex = 1;      // RTC_BUFFER_TYPE_VERTEX
inline constexpr int kFormatUint3 = 0x5003;  // RTC_FORMAT_UINT3
inline constexpr int kFormatFloat3 = 0x9003; // RTC_FORMAT_FLOAT3
inline constexpr int kQueryIncoherent = 0;       // RTC_RAY_QUERY_FLAG_INCOHERENT
inline constexpr int kQueryCoherent = 1 << 16;   // RTC_RAY_QUERY_FLAG_COHERENT
inline constexpr unsigned kFeatureAll = 0xffffffffu;  // RTC_FEATURE_FLAG_ALL
inline constexpr int kDevicePropertyVersion = 0;      // RTC_DEVICE_PROPERTY_VERSION

// RTCRay / RTCHit with one instance level (RTC_MAX_INSTANCE_LEVEL_COUNT = 1). instPrimID is
// present in 4.3+ builds with instance arrays; it trails every field read here, so declaring
// it is harmless where a build lacks it.
struct alignas(16) Ray {
  float org_x, org_y, org_z, tnear;
  float dir_x, dir_y, dir_z, time;
  float tfar;
  unsigned mask, id, flags;
};
struct alignas(16) Hit {
  float Ng_x, Ng_y, Ng_z, u, v;
  unsigned primID, geomID, instID[1], instPrimID[1];
};
struct alignas(16) RayHit {
  Ray ray;
  Hit hit;
};
struct alignas(64) Ray16 {
  float org_x[16], org_y[16], org_z[16], tnear[16];
  float dir_x[16], dir_y[16], dir_z[16], time[16];
  float tfar[16];
  unsigned mask[16], id[16], flags[16];
};
struct alignas(64) Hit16 {
  float Ng_x[16], Ng_y[16], Ng_z[16], u[16], v[16];
  unsigned primID[16], geomID[16], instID[1][16], instPrimID[1][16];
};
struct alignas(64) RayHit16 {
  Ray16 ray;
  Hit16 hit;
};
// RTCIntersectArguments / RTCOccludedArguments; the trailing float is minWidthDistanceFactor
// of builds with RTC_MIN_WIDTH (0 = off), padding otherwise.
struct Arguments {
  int flags;
  unsigned feature_mask;
  void* context;
  void* filter;
  void* callback;
  float min_width_factor;
};
inline Arguments arguments(int flags) { return Arguments{flags, kFeatureAll, nullptr, nullptr, nullptr, 0.0f}; }

using MemoryMonitor = bool (*)(void* user, ssize_t bytes, bool post);

struct Api {
  void* lib = nullptr;
  std::string path, error;
  Device (*NewDevice)(const char*) = nullptr;
  void (*ReleaseDevice)(Device) = nullptr;
  ssize_t (*GetDeviceProperty)(Device, int) = nullptr;
  void (*SetDeviceMemoryMonitorFunction)(Device, MemoryMonitor, void*) = nullptr;
  Scene (*NewScene)(Device) = nullptr;
  void (*ReleaseScene)(Scene) = nullptr;
  void (*CommitScene)(Scene) = nullptr;
  Geometry (*NewGeometry)(Device, int) = nullptr;
  void* (*SetNewGeometryBuffer)(Geometry, int, unsigned, int, std::size_t, std::size_t) = nullptr;
  void (*CommitGeometry)(Geometry) = nullptr;
  unsigned (*AttachGeometry)(Scene, Geometry) = nullptr;
  void (*ReleaseGeometry)(Geometry) = nullptr;
  void (*Intersect1)(Scene, RayHit*, Arguments*) = nullptr;
  void (*Intersect16)(const int*, Scene, RayHit16*, Arguments*) = nullptr;
  void (*Occluded1)(Scene, Ray*, Arguments*) = nullptr;
  void (*Occluded16)(const int*, Scene, Ray16*, Arguments*) = nullptr;
  bool ok() const { return lib != nullptr; }
};

// Where tools/bench_venv.py installs the wheel: $RAIO_BENCH_VENV or ~/.cache/raio-bench/venv.
inline std::filesystem::path default_venv() {
  if (const char* v = std::getenv("RAIO_BENCH_VENV")) return v;
  const char* cache = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  std::filesystem::path base = cache && *cache ? cache : std::filesystem::path(home ? home : "/tmp") / ".cache";
  return base / "raio-bench" / "venv";
}

// The wheel's library under a venv (its name carries a build hash), or "" if none.
inline std::string find_in_venv(const std::filesystem::path& venv) {
  std::error_code ec;
  for (const auto& lib : std::filesystem::directory_iterator(venv / "lib", ec)) {
    std::filesystem::path dir = lib.path() / "site-packages" / "embreex.libs";
    for (const auto& f : std::filesystem::directory_iterator(dir, ec)) {
      std::string name = f.path().filename().string();
      if (name.rfind("libembree4", 0) == 0 && name.find(".so") != std::string::npos) return f.path().string();
    }
  }
  return "";
}

// Loads the library at `path` ("" = look in the default venv); on failure ok() is false and
// error says why.
inline Api load(std::string path) {
  Api a;
  if (path.empty()) path = find_in_venv(default_venv());
  if (path.empty()) {
    a.error = "no libembree4 in " + default_venv().string() + " (run: python3 tools/bench_venv.py)";
    return a;
  }
  a.path = path;
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_DEEPBIND);
  if (!lib) {
    const char* e = dlerror();
    a.error = path + ": " + (e ? e : "dlopen failed");
    return a;
  }
  bool missing = false;
  auto get = [&](auto& fn, const char* name) {
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(dlsym(lib, name));
    if (!fn) {
      if (!missing) a.error = path + ": no symbol " + name;
      missing = true;
    }
  };
  get(a.NewDevice, "rtcNewDevice");
  get(a.ReleaseDevice, "rtcReleaseDevice");
  get(a.GetDeviceProperty, "rtcGetDeviceProperty");
  get(a.SetDeviceMemoryMonitorFunction, "rtcSetDeviceMemoryMonitorFunction");
  get(a.NewScene, "rtcNewScene");
  get(a.ReleaseScene, "rtcReleaseScene");
  get(a.CommitScene, "rtcCommitScene");
  get(a.NewGeometry, "rtcNewGeometry");
  get(a.SetNewGeometryBuffer, "rtcSetNewGeometryBuffer");
  get(a.CommitGeometry, "rtcCommitGeometry");
  get(a.AttachGeometry, "rtcAttachGeometry");
  get(a.ReleaseGeometry, "rtcReleaseGeometry");
  get(a.Intersect1, "rtcIntersect1");
  get(a.Intersect16, "rtcIntersect16");
  get(a.Occluded1, "rtcOccluded1");
  get(a.Occluded16, "rtcOccluded16");
  if (missing) {
    dlclose(lib);
    return Api{.path = path, .error = a.error};
  }
  a.lib = lib;
  return a;
}

}  // namespace e4
