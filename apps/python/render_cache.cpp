#include "render_cache.h"

#include <cstring>

namespace raio::python {
namespace {

template <typename T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_request(const app::BackendRequest& a, const app::BackendRequest& b) {
  return a.backend == b.backend && a.threads == b.threads && a.cpu_batch == b.cpu_batch && a.device == b.device &&
         a.validation == b.validation;
}

SceneAdditions additions(const PreparedScene& p, std::size_t fitted_words) {
  SceneAdditions a;
  a.sky = p.sky;
  a.has_sky = p.has_sky;
  a.lights = p.lights;
  a.refs = p.textures.refs;
  a.words = p.textures.words.size();
  if (a.words > fitted_words)
    a.words_after_fitted.assign(p.textures.words.begin() + std::ptrdiff_t(fitted_words), p.textures.words.end());
  return a;
}

}  // namespace

bool SceneAdditions::operator==(const SceneAdditions& o) const {
  return std::memcmp(&sky, &o.sky, sizeof sky) == 0 && has_sky == o.has_sky && same_bytes(lights, o.lights) &&
         same_bytes(refs, o.refs) && words == o.words && same_bytes(words_after_fitted, o.words_after_fitted);
}

RenderJob cached_job(const Scene& scene, const RenderSettings& settings, RenderCache& cache, Reuse& reuse) {
  reuse.scene = cache.accel == settings.accel;
  if (!reuse.scene) {
    cache.accel.reset();
    cache.loaded.reset();  // the devices hold the old fit
    cache.fitted = prepare_scene(scene, settings.accel);
    const PreparedScene& f = cache.fitted;
    cache.sizes = {f.sky, f.has_sky, f.lights.size(), f.textures.refs.size(), f.textures.words.size()};
  }
  cache.accel.reset();  // lent: given back by give_back_fitted, lost if the job fails
  RenderJob job = make_render_job(scene, settings, std::move(cache.fitted));
  cache.lent = settings.accel;
  return job;
}

void give_back_fitted(RenderJob& job, RenderCache& cache) {
  PreparedScene& p = job.prepared;
  const FittedSizes& n = cache.sizes;
  const std::optional<Accel> accel = cache.lent;
  cache.lent.reset();
  if (!accel || p.lights.size() < n.lights || p.textures.refs.size() < n.refs || p.textures.words.size() < n.words) {
    cache.loaded.reset();  // not what the job was lent: fit again next time
    return;
  }
  p.sky = n.sky;
  p.has_sky = n.has_sky;
  p.lights.resize(n.lights);
  p.textures.refs.resize(n.refs);
  p.textures.words.resize(n.words);
  cache.fitted = std::move(p);
  cache.accel = accel;
}

std::vector<Backend*> cached_devices(const RenderJob& job, const app::BackendRequest& request, RenderCache& cache,
                                     Reuse& reuse, std::string& reason) {
  try {
    reuse.devices = cache.request && same_request(*cache.request, request);
    if (!reuse.devices) {
      cache.request.reset();
      cache.loaded.reset();
      cache.devices = {};  // the old devices go before new ones start (one Vulkan device each)
      cache.devices = app::make_devices(request);
      cache.request = request;
    }
    SceneAdditions now = additions(job.prepared, cache.sizes.words);
    reuse.upload = cache.loaded && *cache.loaded == now;
    if (!reuse.upload) {
      cache.loaded.reset();
      for (const auto& d : cache.devices.devices) d->load_scene(job.prepared);
      cache.loaded = std::move(now);
    }
  } catch (...) {
    cache.request.reset();
    cache.loaded.reset();
    cache.devices = {};
    throw;
  }
  reason = cache.devices.reason;
  return cache.devices.pointers();
}

}  // namespace raio::python
