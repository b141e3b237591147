#include "command_slot.h"

#include "context.h"
#include "vk_check.h"

namespace raio::vk {

CommandSlot::CommandSlot(const Context& ctx, bool fence_signaled) : device_(ctx.device()) {
  VkCommandPoolCreateInfo pci{};
  pci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = ctx.queue_family();
  RAIO_VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &pool_));
  VkCommandBufferAllocateInfo ai{};
  ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  RAIO_VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd_));
  VkFenceCreateInfo fci{};
  fci.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
  fci.flags = fence_signaled ? VkFenceCreateFlags(VK_FENCE_CREATE_SIGNALED_BIT) : VkFenceCreateFlags(0);
  RAIO_VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence_));
}

CommandSlot::~CommandSlot() {
  if (fence_) vkDestroyFence(device_, fence_, nullptr);
  if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);  // frees cmd_ with it
}

}  // namespace raio::vk
