// What `raio info` and device choice know about a Vulkan physical device.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace raio::vk {

struct DeviceInfo {
  std::uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  std::string name;
  std::string type;    // discrete, integrated, virtual, cpu, other
  std::string driver;  // driver name and info, e.g. "llvmpipe: Mesa 22.3.6 (LLVM 15.0.6)"
  std::string api_version;  // "1.3.230"
  std::uint32_t api_version_raw = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t device_id = 0;
  std::uint64_t max_storage_buffer_range = 0;
  std::uint64_t max_uniform_buffer_range = 0;
  std::uint32_t max_push_constants = 0;
  std::uint32_t max_workgroup_invocations = 0;
  std::uint32_t max_workgroup_count[3] = {0, 0, 0};
  std::uint32_t max_shared_memory = 0;
  std::uint32_t subgroup_size = 0;
  bool subgroup_arithmetic = false;  // in compute shaders
  float timestamp_period_ns = 0.0f;
  std::uint32_t timestamp_valid_bits = 0;  // of the chosen compute queue family; 0: none
  std::uint64_t device_local_bytes = 0;    // largest device-local heap
  bool has_compute_queue = false;
  bool scalar_block_layout = false;
  // Raio can run on it: Vulkan 1.2, a compute queue, scalar layout, subgroup arithmetic.
  bool usable() const;
  std::string why_unusable() const;  // empty when usable
};


}  // namespace raio::vk
