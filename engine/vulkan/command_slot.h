// One resettable primary command buffer with its pool and fence: what every submitter here
// (the backend's tile submits, the preview's present) records into and waits on.
#pragma once
#include <functional>

#include <vulkan/vulkan.h>

namespace raio::vk {

class Context;

class CommandSlot {
 public:
  // fence_signaled: the fence starts signalled (for loops that wait before recording).
  CommandSlot(const Context& ctx, bool fence_signaled);
  ~CommandSlot();
  CommandSlot(const CommandSlot&) = delete;
  CommandSlot& operator=(const CommandSlot&) = delete;

  VkCommandPool pool() const { return pool_; }
  VkCommandBuffer cmd() const { return cmd_; }
  VkFence fence() const { return fence_; }
  // cmd() as an lvalue, for VkSubmitInfo::pCommandBuffers.
  const VkCommandBuffer* cmd_ptr() const { return &cmd_; }
  const VkFence* fence_ptr() const { return &fence_; }
  // Records cmd() with `record`, submits it to ctx's queue and waits for it (one-off work:
  // clears, film copies). The fence must be unsignalled (the slot is idle).
  void run(const Context& ctx, const std::function<void(VkCommandBuffer)>& record);

 private:
  VkDevice device_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
};

}  // namespace raio::vk
