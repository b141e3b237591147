#include "backend_choice.h"

#include "cpu/cpu_backend.h"
#include "engine/error.h"
#ifdef RAIO_HAS_VULKAN
#include "engine/vulkan/vulkan_backend.h"
#endif

namespace raio::app {

BackendChoice choose_backend(const BackendRequest& req) {
  BackendChoice c;
  if (req.backend == "cpu") {
    c.backend = cpu::make_cpu_backend(req.threads, req.cpu_batch ? req.cpu_batch : cpu::kBatchPixels);
    return c;
  }
  if (req.backend == "vulkan") {
#ifdef RAIO_HAS_VULKAN
    c.backend = vk::make_vulkan_backend({req.device, req.validation});
    return c;
#else
    throw Error("--backend", "vulkan: this build has no Vulkan backend");
#endif
  }
  if (req.backend != "auto") throw Error("--backend", "unknown backend '" + req.backend + "' (auto, cpu, vulkan)");
#ifdef RAIO_HAS_VULKAN
  // A software rasteriser such as lavapipe runs on the same cores as the CPU path, slower:
  // using it is a choice (--backend vulkan), never the default.
  if (vk::hardware_gpu_present()) {
    c.backend = vk::make_vulkan_backend({req.device, req.validation});
    c.reason = "auto: a hardware GPU is present";
    return c;
  }
  c.reason = "auto: no hardware GPU (a CPU-based Vulkan device is not used by default)";
#else
  c.reason = "auto: built without Vulkan";
#endif
  c.backend = cpu::make_cpu_backend(req.threads, req.cpu_batch ? req.cpu_batch : cpu::kBatchPixels);
  return c;
}

std::size_t validation_messages() {
#ifdef RAIO_HAS_VULKAN
  return vk::validation_message_count();
#else
  return 0;
#endif
}

}  // namespace raio::app
