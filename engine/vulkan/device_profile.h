// Everything specific to one kind of Vulkan device, chosen once when the device is made and
// handed to the kernels as specialization constants (kernels/shared/bindings.h), so neither the
// shared headers nor the rest of the backend test for a driver. Two profiles:
//  - cpu-simd (lavapipe/llvmpipe): every read through a texel view (a texel fetch is a
//    branch-free gather; a storage load is a loop over the SIMD lanes), a dispatch dealt into
//    one contiguous range of workgroups per thread (LP_NUM_THREADS, else the CPU count),
//    128 Ki-pixel tiles (docs/vulkan.md measured 64 Ki-512 Ki) and none below 32 Ki.
//  - gpu: storage-buffer reads, one range (workgroups are scheduled dynamically), 1 Mi-pixel
//    tiles to fill the device (not measured here: no GPU was lent).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include "device_info.h"

namespace raio::vk {

struct DeviceProfile {
  std::string name;  // "cpu-simd" or "gpu"
  bool texel_reads = false;
  std::uint32_t dispatch_ranges = 1;
  std::size_t preferred_tile_pixels = std::size_t(1) << 20;
  std::size_t min_tile_pixels = std::size_t(1) << 12;  // below this, a tile's fixed cost dominates
};

// The profile a device gets: "" by its driver, or "cpu-simd" / "gpu" (tests run the GPU
// profile on lavapipe). Throws Error("vulkan", ...) for another name.
DeviceProfile profile_for(const DeviceInfo& device, const std::string& forced = "");

}  // namespace raio::vk
