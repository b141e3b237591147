// The Vulkan compute backend: the frame graph's passes as SPIR-V dispatches on one compute
// queue, one submit per tile and sample chunk; the film stays in device memory until resolve. See graph_recorder.h for how a tile is
// recorded and kernels/shared/bindings.h for the kernels' interface.
#pragma once
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "device_info.h"
#include "engine/backend.h"

namespace raio::vk {

class Context;

struct VulkanOptions {
  std::string device;  // "" = default choice (discrete, then integrated, then any), INDEX or NAME substring
  bool validation = false;  // VK_LAYER_KHRONOS_validation with synchronization validation
  std::string profile;      // "" by the driver; "cpu-simd" or "gpu" to force one (tests)
  // An existing device to share (the preview's presenter); device and validation are then its.
  std::shared_ptr<Context> context;
};

inline VulkanOptions vulkan_options(std::string device, bool validation) {
  VulkanOptions o;
  o.device = std::move(device);
  o.validation = validation;
  return o;
}

// Throws raio::Error("vulkan", "no Vulkan device ...") when none can be made.
std::unique_ptr<Backend> make_vulkan_backend(const VulkanOptions& options);

// Validation messages (warnings and errors) seen since the process started.
std::size_t validation_message_count();
// The latest of them, oldest first (at most 32), for reports.
std::vector<std::string> recent_validation_messages();

// Any discrete or integrated GPU with Vulkan (for --backend auto). False when Vulkan itself
// is missing.
bool hardware_gpu_present();

// Every physical device the loader reports; empty when Vulkan is missing.
std::vector<DeviceInfo> list_devices();

}  // namespace raio::vk
