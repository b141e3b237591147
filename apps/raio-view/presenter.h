// The window's Vulkan side: surface, swapchain and one frame in flight. Each frame the image
// (mean radiance) is encoded to sRGB 8-bit with the same transfer as PNG output, written to a
// host-visible staging buffer and copied into the acquired swapchain image
// (vkCmdCopyBufferToImage), so either backend's film is presented the same way. On request
// the presented image is copied back, to prove the bytes on screen are the bytes written.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "engine/vulkan/buffer.h"
#include "engine/vulkan/command_slot.h"
#include "engine/vulkan/context.h"

struct GLFWwindow;

namespace raio::view {

class Presenter {
 public:
  // device_spec as in `raio --device`; validation enables the Khronos layer on this device too.
  Presenter(GLFWwindow* window, const std::string& device_spec, bool validation, std::uint32_t width,
            std::uint32_t height);
  ~Presenter();
  Presenter(const Presenter&) = delete;
  Presenter& operator=(const Presenter&) = delete;

  // Presents `mean` (width*height pixels, row-major from the top). readback: wait for the frame
  // and compare the swapchain image's bytes with the uploaded ones (see readback_mismatches).
  void present(const std::vector<glm::vec3>& mean, bool readback);
  // Pixels that differed in the last readback; 0 when the presented image is the uploaded one.
  std::size_t readback_mismatches() const { return mismatches_; }
  std::string format_name() const;
  std::string device_name() const { return ctx_->info().name; }
  // The device it presents on, for a Vulkan backend rendering there too (one context, one queue).
  const std::shared_ptr<vk::Context>& context() const { return ctx_; }

 private:
  void create_swapchain();
  void destroy_swapchain();
  void encode(const std::vector<glm::vec3>& mean);
  void record(std::uint32_t index, bool readback);

  GLFWwindow* window_;
  std::shared_ptr<vk::Context> ctx_;
  std::uint32_t width_, height_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkSurfaceFormatKHR format_{};
  VkExtent2D extent_{};
  std::vector<VkImage> images_;
  std::vector<VkSemaphore> rendered_;  // one per swapchain image, waited on by present
  VkSemaphore acquired_ = VK_NULL_HANDLE;
  std::optional<vk::CommandSlot> slot_;  // made once the surface is known to be presentable
  vk::Buffer staging_;
  vk::Buffer readback_;
  std::size_t mismatches_ = 0;
};

}  // namespace raio::view
