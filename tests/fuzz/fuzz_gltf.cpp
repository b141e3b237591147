// Fuzz target: bytes in as a .gltf or .glb, through the loader, the scene preparation (BVH)
// and a small CPU render. Built two ways (tests/fuzz/CMakeLists.txt): with libFuzzer
// (fuzz_gltf, clang, RAIO_FUZZ=ON) to search, and with a plain main (fuzz_gltf_replay) that
// CTest runs over the seed corpus on every build, so each finding stays fixed.
//
// Bad input must end in raio::Error; anything else that escapes, a sanitizer report, or an
// invariant below that does not hold is a finding (abort()).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>

#include "cpu/cpu_backend.h"
#include "engine/error.h"
#include "engine/gltf_loader.h"
#include "engine/renderer.h"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "fuzz_gltf: invariant broken: %s\n", what);
  std::abort();
}
#define FUZZ_CHECK(cond) \
  do {                   \
    if (!(cond)) finding(#cond); \
  } while (0)

bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// What every loaded scene promises the renderer (engine/scene.h, engine/gltf_loader.h).
void check_scene(const raio::Scene& s) {
  FUZZ_CHECK(!s.materials.empty());
  FUZZ_CHECK(s.normals.empty() || s.normals.size() == s.triangles.size());
  FUZZ_CHECK(s.triangles.size() <= raio::kMaxTriangles);
  for (std::size_t i = 0; i < s.triangles.size(); ++i) {
    const raio::gpu::Triangle& t = s.triangles[i];
    FUZZ_CHECK(t.id == i);
    FUZZ_CHECK(t.material < s.materials.size());
    FUZZ_CHECK(finite(t.v0) && finite(t.v1) && finite(t.v2));
  }
  for (const auto& n : s.normals) FUZZ_CHECK(finite(n.n0) && finite(n.n1) && finite(n.n2));
  for (const auto& m : s.materials)
    FUZZ_CHECK(finite(m.diffuse) && finite(m.specular) && finite(m.ambient) && finite(m.mirror) &&
               std::isfinite(m.shininess));
  for (const auto& l : s.lights) FUZZ_CHECK(finite(l.position) && finite(l.direction) && finite(l.intensity));
  for (const auto& c : s.cameras) {
    for (int k = 0; k < 4; ++k) FUZZ_CHECK(finite(glm::vec3(c.to_world[k])) && std::isfinite(c.to_world[k][3]));
    FUZZ_CHECK(std::isfinite(c.yfov) && std::isfinite(c.aspect) && std::isfinite(c.xmag) && std::isfinite(c.ymag));
  }
  FUZZ_CHECK(s.triangles.empty() || (s.bounds.valid() && finite(s.bounds.lo) && finite(s.bounds.hi)));
}

struct Harness {
  std::unique_ptr<raio::Backend> cpu = raio::cpu::make_cpu_backend(1);
  raio::GltfOptions options;
  Harness() {
    // Within the documented limits a 64 KiB file can still instance millions of triangles
    // (every node naming one big mesh); the search caps scenes lower to stay inside its
    // memory limit. The loader's own limit is tested in tests/test_gltf_hostile.cpp.
    options.max_triangles = std::size_t{1} << 20;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Harness h;
  raio::Scene scene;
  try {
    // External buffer URIs resolve inside tests/fuzz/assets (the seed .gltf files' .bin).
    scene = raio::load_gltf_bytes(std::span<const unsigned char>(data, size), "fuzz.gltf", RAIO_FUZZ_ASSETS,
                                  h.options);
  } catch (const raio::Error&) {
    return 0;  // refused cleanly: the expected end of most inputs
  }
  check_scene(scene);
  raio::RenderSettings rs;
  rs.width = 16;
  rs.height = 12;
  rs.spp = 1;
  rs.depth = 2;
  rs.aov = true;
  try {
    const raio::RenderJob job = raio::make_render_job(scene, rs);
    h.cpu->load_scene(job.prepared);
    const raio::RenderResult r = raio::render_frame(job, *h.cpu);
    FUZZ_CHECK(r.image.size() == std::size_t(rs.width) * rs.height && r.aov.size() == r.image.size());
    FUZZ_CHECK(r.stats.primary_rays == std::uint64_t(rs.width) * rs.height * rs.spp);
    for (const auto& a : r.aov) FUZZ_CHECK(a.primid == raio::gpu::RAIO_NO_HIT || a.primid < scene.triangles.size());
  } catch (const raio::Error&) {
    // e.g. more lights than the renderer supports: refused with a message, as it should be.
  }
  return 0;
}
