// Renders a scene through the installed library and writes it with every AOV:
//   consumer SCENE OUT.exr WIDTH HEIGHT SPP
// run.sh compares the image with the installed `raio render`'s, pixel for pixel.
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "cpu/cpu_backend.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "scene_source.h"
#ifdef CONSUMER_HAS_VULKAN
#include "engine/vulkan/vulkan_backend.h"
#endif

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: consumer SCENE OUT.exr WIDTH HEIGHT SPP\n");
    return 2;
  }
  try {
    raio::RenderSettings s;
    s.width = std::uint32_t(std::atoi(argv[3]));
    s.height = std::uint32_t(std::atoi(argv[4]));
    s.spp = std::uint32_t(std::atoi(argv[5]));
    s.aov = true;
    const raio::Scene scene = raio::load_scene_spec(argv[1]);
    raio::RenderJob job = raio::make_render_job(scene, s);
    auto backend = raio::cpu::make_cpu_backend(1);
    backend->load_scene(job.prepared);
    const raio::RenderResult r = raio::render_frame(job, *backend);
    raio::write_image(argv[2], r, {"depth", "normal", "albedo", "primid"});
#ifdef CONSUMER_HAS_VULKAN
    std::printf("consumer: %zu Vulkan device(s)\n", raio::vk::list_devices().size());
#endif
    std::printf("consumer: %ux%u, %zu triangles, %s\n", r.width, r.height, job.triangles, r.stats.device.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
