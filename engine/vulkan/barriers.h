// Whole-buffer memory barrier, the one shape the graph recorder and the preview both record.
#pragma once
#include <vulkan/vulkan.h>

namespace raio::vk {

inline VkBufferMemoryBarrier buffer_barrier(VkBuffer b, VkAccessFlags src, VkAccessFlags dst) {
  VkBufferMemoryBarrier bb{};
  bb.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
  bb.srcAccessMask = src;
  bb.dstAccessMask = dst;
  bb.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  bb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  bb.buffer = b;
  bb.offset = 0;
  bb.size = VK_WHOLE_SIZE;
  return bb;
}

}  // namespace raio::vk
