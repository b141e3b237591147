// Buffers with their own memory (a frame holds a few dozen, far below any allocation limit).
// Two placements: `device` prefers device-local memory and is mapped only when that memory
// is also host-visible (lavapipe, integrated GPUs, resizable BAR); `host` must be host-visible
// and coherent (film, AOV, counters: read back once per tile).
#pragma once
#include <cstddef>
#include <cstdint>

#include <vulkan/vulkan.h>

namespace raio::vk {

class Context;

enum class Placement { device, host };

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, Placement placement);
  ~Buffer();
  Buffer(Buffer&& o) noexcept;
  Buffer& operator=(Buffer&& o) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer get() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  void* mapped() const { return mapped_; }  // null when not host-visible
  explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
};

// Writes bytes into a buffer: a memcpy when it is mapped, otherwise through a staging buffer
// and a one-off transfer that this call waits for (scene upload only, never mid-frame).
void upload(const Context& ctx, VkCommandPool pool, const Buffer& dst, const void* data, std::size_t bytes);

}  // namespace raio::vk
