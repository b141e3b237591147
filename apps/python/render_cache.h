// What one loaded scene's renders keep for the next (Python's Scene.render): the scene fitted
// for an acceleration choice (prepare_scene: the BVH), the devices made for a device request
// (Vulkan contexts, compiled kernels, CPU threads), and what those devices were given
// (load_scene: uploads, the CPU's wide BVH). A render reuses each part whose inputs are the
// same and remakes the rest, so the image never depends on what ran before: the reused part
// is the one a fresh render would have made, compared, not assumed.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "backend_choice.h"
#include "engine/prepared_scene.h"
#include "engine/renderer.h"

namespace raio::python {

// What a job's scene adds to the fitted one (engine/renderer.cpp: the sky, the environment's
// texels, a default light); the devices hold the fitted scene plus these.
struct SceneAdditions {
  gpu::SkyParams sky{};
  bool has_sky = false;
  std::vector<gpu::Light> lights;
  std::vector<gpu::TextureRef> refs;
  std::vector<std::uint32_t> words_after_fitted;  // the environment's texels
  std::size_t words = 0;
  bool operator==(const SceneAdditions& o) const;
};

// What the fitted scene was before a job added to it (see cached_job, give_back_fitted).
struct FittedSizes {
  gpu::SkyParams sky{};
  bool has_sky = false;
  std::size_t lights = 0, refs = 0, words = 0;
};

struct RenderCache {
  std::optional<Accel> accel;  // `fitted` is prepare_scene(scene, *accel)
  PreparedScene fitted;
  std::optional<Accel> lent;   // fitted for it, lent to a job now
  FittedSizes sizes;
  std::optional<app::BackendRequest> request;  // made `devices`
  app::DeviceSet devices;
  std::optional<SceneAdditions> loaded;  // the devices hold fitted + these
};

// What a render reused (stats["reused"]).
struct Reuse {
  bool scene = false;    // the fitted scene (no BVH build)
  bool devices = false;  // the devices (no device start)
  bool upload = false;   // the devices' copy of the scene (no load_scene)
};

// A job over the cache's fitted scene (fitted first when settings.accel differs), lent to the
// job without a copy (a copy of a million triangles and their BVH is most of a small render).
RenderJob cached_job(const Scene& scene, const RenderSettings& settings, RenderCache& cache, Reuse& reuse);
// The job's scene back into the cache, the job's additions taken off: make_render_job only
// sets the sky and appends the environment's texture and a default light
// (engine/renderer.cpp, add_prepared); tests/python/test_reuse.py checks that a render after
// others equals a fresh one bit for bit.
void give_back_fitted(RenderJob& job, RenderCache& cache);

// The cache's devices, made when the request differs, with the job's scene loaded when they
// do not hold it already. On failure the cache keeps no devices.
std::vector<Backend*> cached_devices(const RenderJob& job, const app::BackendRequest& request, RenderCache& cache,
                                     Reuse& reuse, std::string& reason);

}  // namespace raio::python
