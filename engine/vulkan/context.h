// Instance, validation messenger, device choice, logical device and compute queue: the part
// of Vulkan every other piece of engine/vulkan/ builds on. Owns them; destroys in reverse.
#pragma once
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "device_info.h"

namespace raio::vk {

// A Vulkan 1.2 instance, with VK_LAYER_KHRONOS_validation and synchronization validation
// when asked (throws if the layer is not installed).
class Instance {
 public:
  // extra_extensions: e.g. the window system's surface extensions (raio-view); the compute
  // path needs none.
  explicit Instance(bool validation, const std::vector<const char*>& extra_extensions = {});
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  VkInstance get() const { return instance_; }
  std::vector<VkPhysicalDevice> physical_devices() const;

 private:
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
};

DeviceInfo describe(VkPhysicalDevice phys, std::uint32_t index);
// Compute-capable queue family, preferring one with timestamps; UINT32_MAX when none.
std::uint32_t compute_queue_family(VkPhysicalDevice phys);

// "" picks discrete, then integrated, then any usable device; a number picks that index; any
// other text the first device whose name contains it (case-insensitive). Throws raio::Error
// listing the devices when nothing fits.
std::uint32_t choose_device(const std::vector<DeviceInfo>& devices, const std::string& spec);

class Context {
 public:
  // The extension lists are for presenting (raio-view: surface and swapchain); compute needs none.
  Context(const std::string& device_spec, bool validation, const std::vector<const char*>& instance_extensions = {},
          const std::vector<const char*>& device_extensions = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_.get(); }
  VkDevice device() const { return device_; }
  VkPhysicalDevice physical() const { return phys_; }
  VkQueue queue() const { return queue_; }
  std::uint32_t queue_family() const { return family_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceLimits& limits() const { return props_.limits; }
  const VkPhysicalDeviceMemoryProperties& memory() const { return memory_; }
  bool validation() const { return validation_; }
  // vkQueueSubmit under the queue's lock: a queue is externally synchronized and the preview's
  // presenter and the backend may share this context from different threads.
  void submit(const VkSubmitInfo& info, VkFence fence) const;
  std::mutex& queue_mutex() const { return queue_mutex_; }

 private:
  Instance instance_;
  bool validation_;
  VkPhysicalDevice phys_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties props_{};
  VkPhysicalDeviceMemoryProperties memory_{};
  DeviceInfo info_;
  std::uint32_t family_ = 0;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  mutable std::mutex queue_mutex_;
};

}  // namespace raio::vk
