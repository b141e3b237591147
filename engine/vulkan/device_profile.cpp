#include "device_profile.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <string_view>
#include <thread>

#include "engine/error.h"

namespace raio::vk {
namespace {

// lavapipe gives each of its threads one T-th of a dispatch, in order (lp_cs_tpool.c), T being
// LP_NUM_THREADS or else the CPU count (lp_screen.c).
std::uint32_t lavapipe_threads() {
  std::uint32_t t = std::thread::hardware_concurrency();
  if (const char* env = std::getenv("LP_NUM_THREADS")) {
    std::string_view v(env);
    std::uint32_t n = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
    if (ec == std::errc() && end == v.data() + v.size()) t = n;
  }
  return std::clamp<std::uint32_t>(t, 1, 32);
}

DeviceProfile cpu_simd() {
  DeviceProfile p;
  p.name = "cpu-simd";
  p.texel_reads = true;
  p.dispatch_ranges = lavapipe_threads();
  p.preferred_tile_pixels = std::size_t(1) << 17;
  // A tile costs ~2 ms beyond its pixels here (five to nine dispatches, each a wake-up of the
  // thread pool and a full flush at its timestamp; at 1 thread, 128 Ki-pixel tiles took 289 ms
  // of passes for a 1024x1024 F9 frame, 4 Ki-pixel ones 697 ms): below 32 Ki pixels that is
  // more than a fifth of the tile (docs/hybrid.md).
  p.min_tile_pixels = std::size_t(1) << 15;
  return p;
}

DeviceProfile gpu() {
  DeviceProfile p;
  p.name = "gpu";
  return p;
}

}  // namespace

DeviceProfile profile_for(const DeviceInfo& d, const std::string& forced) {
  if (forced == "cpu-simd") return cpu_simd();
  if (forced == "gpu") return gpu();
  if (!forced.empty()) throw Error("vulkan", "unknown device profile '" + forced + "' (cpu-simd, gpu)");
  return d.name.find("llvmpipe") != std::string::npos ? cpu_simd() : gpu();
}

}  // namespace raio::vk
