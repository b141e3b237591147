#include "command_slot.h"

#include <limits>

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

void CommandSlot::run(const Context& ctx, const std::function<void(VkCommandBuffer)>& record) {
  RAIO_VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  RAIO_VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  record(cmd_);
  RAIO_VK_CHECK(vkEndCommandBuffer(cmd_));
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  ctx.submit(si, fence_);
  RAIO_VK_CHECK(vkWaitForFences(device_, 1, &fence_, VK_TRUE, std::numeric_limits<std::uint64_t>::max()));
  RAIO_VK_CHECK(vkResetFences(device_, 1, &fence_));
}

CommandSlot::~CommandSlot() {
  if (fence_) vkDestroyFence(device_, fence_, nullptr);
  if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);  // frees cmd_ with it
}

}  // namespace raio::vk
