#include "presenter.h"

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cstring>

#include <tbb/parallel_for.h>

#include "engine/error.h"
#include "engine/image_io.h"
#include "engine/vulkan/barriers.h"
#include "engine/vulkan/vk_check.h"

namespace raio::view {
namespace {

std::vector<const char*> window_instance_extensions() {
  std::uint32_t n = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&n);
  if (!names) throw Error("window", "GLFW found no Vulkan surface support for this display");
  return {names, names + n};
}

bool is_bgr(VkFormat f) { return f == VK_FORMAT_B8G8R8A8_UNORM || f == VK_FORMAT_B8G8R8A8_SRGB; }

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkAccessFlags src_access,
                   VkAccessFlags dst_access, VkPipelineStageFlags src_stage, VkPipelineStageFlags dst_stage) {
  VkImageMemoryBarrier b{};
  b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
  b.srcAccessMask = src_access;
  b.dstAccessMask = dst_access;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

Presenter::Presenter(GLFWwindow* window, const std::string& device_spec, bool validation, std::uint32_t width,
                     std::uint32_t height)
    : window_(window),
      ctx_(std::make_shared<vk::Context>(device_spec, validation, window_instance_extensions(),
                                        std::vector<const char*>{VK_KHR_SWAPCHAIN_EXTENSION_NAME})),
      width_(width),
      height_(height) {
  RAIO_VK_CHECK(glfwCreateWindowSurface(ctx_->instance(), window_, nullptr, &surface_));
  VkBool32 can_present = VK_FALSE;
  RAIO_VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx_->physical(), ctx_->queue_family(), surface_, &can_present));
  if (!can_present)
    throw Error("window", ctx_->info().name + ": its compute queue cannot present to this window");

  slot_.emplace(*ctx_, true);  // signalled: the first present waits on it before recording
  VkSemaphoreCreateInfo sci{};
  sci.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  RAIO_VK_CHECK(vkCreateSemaphore(ctx_->device(), &sci, nullptr, &acquired_));

  const VkDeviceSize bytes = VkDeviceSize(width_) * height_ * 4;
  staging_ = vk::Buffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::Placement::host);
  readback_ = vk::Buffer(*ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::Placement::host);
  create_swapchain();
}

Presenter::~Presenter() {
  vkDeviceWaitIdle(ctx_->device());
  destroy_swapchain();
  if (acquired_) vkDestroySemaphore(ctx_->device(), acquired_, nullptr);
  slot_.reset();
  staging_ = {};
  readback_ = {};
  if (surface_) vkDestroySurfaceKHR(ctx_->instance(), surface_, nullptr);
}

std::string Presenter::format_name() const {
  switch (format_.format) {
    case VK_FORMAT_B8G8R8A8_UNORM: return "B8G8R8A8_UNORM";
    case VK_FORMAT_R8G8B8A8_UNORM: return "R8G8B8A8_UNORM";
    case VK_FORMAT_B8G8R8A8_SRGB: return "B8G8R8A8_SRGB";
    case VK_FORMAT_R8G8B8A8_SRGB: return "R8G8B8A8_SRGB";
    default: return "format " + std::to_string(int(format_.format));
  }
}

void Presenter::create_swapchain() {
  VkSurfaceCapabilitiesKHR caps{};
  RAIO_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_->physical(), surface_, &caps));
  std::uint32_t n = 0;
  RAIO_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_->physical(), surface_, &n, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(n);
  RAIO_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(ctx_->physical(), surface_, &n, formats.data()));
  // The bytes are sRGB-encoded on the host (as in PNG files) and copied raw, so a UNORM image
  // shows them as they are; an SRGB image also does (copies never convert), hence either works.
  bool found = false;
  for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_B8G8R8A8_SRGB,
                        VK_FORMAT_R8G8B8A8_SRGB}) {
    for (const auto& f : formats)
      if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
        format_ = f;
        found = true;
        break;
      }
    if (found) break;
  }
  if (!found) throw Error("swapchain", "the window offers no 8-bit RGBA/BGRA sRGB surface format (24-bit display?)");
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if ((caps.supportedUsageFlags & usage) != usage)
    throw Error("swapchain", "the images cannot be copied to and from (no transfer usage)");

  RAIO_VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_->physical(), surface_, &n, nullptr));
  std::vector<VkPresentModeKHR> modes(n);
  RAIO_VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(ctx_->physical(), surface_, &n, modes.data()));
  // Mailbox when offered: the preview renders far below the refresh rate, so never block on it.
  VkPresentModeKHR mode = VK_PRESENT_MODE_FIFO_KHR;
  if (std::find(modes.begin(), modes.end(), VK_PRESENT_MODE_MAILBOX_KHR) != modes.end())
    mode = VK_PRESENT_MODE_MAILBOX_KHR;

  extent_ = caps.currentExtent;
  if (extent_.width == UINT32_MAX) {
    extent_.width = std::clamp(width_, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent_.height = std::clamp(height_, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  std::uint32_t count = caps.minImageCount + 1;
  if (caps.maxImageCount) count = std::min(count, caps.maxImageCount);
  VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                        VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR, VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR})
    if (caps.supportedCompositeAlpha & a) {
      alpha = a;
      break;
    }

  VkSwapchainCreateInfoKHR ci{};
  ci.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
  ci.surface = surface_;
  ci.minImageCount = count;
  ci.imageFormat = format_.format;
  ci.imageColorSpace = format_.colorSpace;
  ci.imageExtent = extent_;
  ci.imageArrayLayers = 1;
  ci.imageUsage = usage;
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = caps.currentTransform;
  ci.compositeAlpha = alpha;
  ci.presentMode = mode;
  ci.clipped = VK_TRUE;
  ci.oldSwapchain = VK_NULL_HANDLE;
  RAIO_VK_CHECK(vkCreateSwapchainKHR(ctx_->device(), &ci, nullptr, &swapchain_));
  RAIO_VK_CHECK(vkGetSwapchainImagesKHR(ctx_->device(), swapchain_, &n, nullptr));
  images_.resize(n);
  RAIO_VK_CHECK(vkGetSwapchainImagesKHR(ctx_->device(), swapchain_, &n, images_.data()));
  VkSemaphoreCreateInfo sci{};
  sci.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
  rendered_.assign(n, VK_NULL_HANDLE);
  for (auto& s : rendered_) RAIO_VK_CHECK(vkCreateSemaphore(ctx_->device(), &sci, nullptr, &s));
}

void Presenter::destroy_swapchain() {
  for (auto s : rendered_) vkDestroySemaphore(ctx_->device(), s, nullptr);
  rendered_.clear();
  images_.clear();
  if (swapchain_) vkDestroySwapchainKHR(ctx_->device(), swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
}

void Presenter::encode(const std::vector<glm::vec3>& mean) {
  if (mean.size() != std::size_t(width_) * height_) throw Error("present", "image size does not match the window");
  auto* px = static_cast<std::uint8_t*>(staging_.mapped());
  const int r = is_bgr(format_.format) ? 2 : 0, b = 2 - r;
  tbb::parallel_for(std::uint32_t(0), height_, [&](std::uint32_t y) {
    for (std::size_t i = std::size_t(y) * width_, end = i + width_; i < end; ++i) {
      px[4 * i + std::size_t(r)] = linear_to_srgb8(mean[i].x);
      px[4 * i + 1] = linear_to_srgb8(mean[i].y);
      px[4 * i + std::size_t(b)] = linear_to_srgb8(mean[i].z);
      px[4 * i + 3] = 255;
    }
  });
}

void Presenter::record(std::uint32_t index, bool readback) {
  VkImage image = images_[index];
  VkCommandBufferBeginInfo bi{};
  bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  RAIO_VK_CHECK(vkBeginCommandBuffer(slot_->cmd(), &bi));
  // The acquire semaphore is waited on at the transfer stage, so the transition starts there.
  image_barrier(slot_->cmd(), image, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0,
                VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
  const std::uint32_t w = std::min(width_, extent_.width), h = std::min(height_, extent_.height);
  if (w != extent_.width || h != extent_.height) {
    // A window manager gave a bigger window than asked for: black around the image.
    const VkClearColorValue black{{0.0f, 0.0f, 0.0f, 1.0f}};
    const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdClearColorImage(slot_->cmd(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &range);
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    mb.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    vkCmdPipelineBarrier(slot_->cmd(), VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0, nullptr, 0,
                         nullptr);
  }
  VkBufferImageCopy region{};
  region.bufferRowLength = width_;
  region.bufferImageHeight = height_;
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {w, h, 1};
  vkCmdCopyBufferToImage(slot_->cmd(), staging_.get(), image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  VkAccessFlags access = VK_ACCESS_TRANSFER_WRITE_BIT;
  if (readback) {
    image_barrier(slot_->cmd(), image, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, access, VK_ACCESS_TRANSFER_READ_BIT,
                  VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT);
    vkCmdCopyImageToBuffer(slot_->cmd(), image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.get(), 1, &region);
    VkBufferMemoryBarrier host = vk::buffer_barrier(readback_.get(), VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT);
    vkCmdPipelineBarrier(slot_->cmd(), VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &host, 0,
                         nullptr);
    layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    access = VK_ACCESS_TRANSFER_READ_BIT;
  }
  // Presentation is ordered by the semaphore; the barrier only changes the layout.
  image_barrier(slot_->cmd(), image, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, access, 0, VK_PIPELINE_STAGE_TRANSFER_BIT,
                VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT);
  RAIO_VK_CHECK(vkEndCommandBuffer(slot_->cmd()));
}

void Presenter::present(const std::vector<glm::vec3>& mean, bool readback) {
  // One frame in flight: the previous copy must be done before the staging buffer is rewritten.
  RAIO_VK_CHECK(vkWaitForFences(ctx_->device(), 1, slot_->fence_ptr(), VK_TRUE, UINT64_MAX));
  std::uint32_t index = 0;
  for (int attempt = 0;; ++attempt) {
    const VkResult r = vkAcquireNextImageKHR(ctx_->device(), swapchain_, UINT64_MAX, acquired_, VK_NULL_HANDLE, &index);
    if (r == VK_SUCCESS || r == VK_SUBOPTIMAL_KHR) break;
    if (r != VK_ERROR_OUT_OF_DATE_KHR || attempt > 2) vk::throw_vk_error("vkAcquireNextImageKHR", r, __FILE__, __LINE__);
    vkDeviceWaitIdle(ctx_->device());
    destroy_swapchain();
    create_swapchain();
  }
  encode(mean);
  RAIO_VK_CHECK(vkResetFences(ctx_->device(), 1, slot_->fence_ptr()));
  record(index, readback);
  const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT;
  VkSubmitInfo si{};
  si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
  si.waitSemaphoreCount = 1;
  si.pWaitSemaphores = &acquired_;
  si.pWaitDstStageMask = &wait_stage;
  si.commandBufferCount = 1;
  si.pCommandBuffers = slot_->cmd_ptr();
  si.signalSemaphoreCount = 1;
  si.pSignalSemaphores = &rendered_[index];
  ctx_->submit(si, slot_->fence());
  VkPresentInfoKHR pi{};
  pi.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &rendered_[index];
  pi.swapchainCount = 1;
  pi.pSwapchains = &swapchain_;
  pi.pImageIndices = &index;
  VkResult r;
  {
    std::lock_guard<std::mutex> lock(ctx_->queue_mutex());  // the backend may share the queue
    r = vkQueuePresentKHR(ctx_->queue(), &pi);
  }
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) {
    vkDeviceWaitIdle(ctx_->device());
    destroy_swapchain();
    create_swapchain();
  } else {
    RAIO_VK_CHECK(r);
  }
  if (readback) {
    RAIO_VK_CHECK(vkWaitForFences(ctx_->device(), 1, slot_->fence_ptr(), VK_TRUE, UINT64_MAX));
    const auto* a = static_cast<const std::uint8_t*>(staging_.mapped());
    const auto* b = static_cast<const std::uint8_t*>(readback_.mapped());
    const std::uint32_t w = std::min(width_, extent_.width), h = std::min(height_, extent_.height);
    mismatches_ = std::size_t(width_) * height_ - std::size_t(w) * h;  // pixels never shown count as wrong
    for (std::uint32_t y = 0; y < h; ++y)
      for (std::uint32_t x = 0; x < w; ++x) {
        const std::size_t i = 4 * (std::size_t(y) * width_ + x);
        mismatches_ += std::memcmp(a + i, b + i, 4) != 0;
      }
  }
}

}  // namespace raio::view
