#include "texel_view.h"

#include <string>
#include <utility>

#include "buffer.h"
#include "context.h"
#include "engine/error.h"
#include "vk_check.h"

namespace raio::vk {

constexpr VkDeviceSize kTexelBytes = 16;

TexelView::TexelView(const Context& ctx, const Buffer& buffer)
    : TexelView(ctx, buffer, VK_FORMAT_R32G32B32A32_UINT, kTexelBytes) {}

TexelView::TexelView(const Context& ctx, const Buffer& buffer, VkFormat format, VkDeviceSize texel_bytes)
    : device_(ctx.device()) {
  const VkDeviceSize texels = buffer.size() / texel_bytes;
  if (texels == 0) throw Error("vulkan", "texel view of a buffer smaller than one texel");
  if (texels > ctx.limits().maxTexelBufferElements)
    throw Error("vulkan", "buffer of " + std::to_string(texels) + " texels exceeds this device's maxTexelBufferElements of " +
                              std::to_string(ctx.limits().maxTexelBufferElements));
  VkBufferViewCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
  ci.buffer = buffer.get();
  ci.format = format;
  ci.offset = 0;
  ci.range = texels * texel_bytes;
  RAIO_VK_CHECK(vkCreateBufferView(device_, &ci, nullptr, &view_));
}

TexelView::~TexelView() { release(); }

TexelView::TexelView(TexelView&& o) noexcept { *this = std::move(o); }

TexelView& TexelView::operator=(TexelView&& o) noexcept {
  if (this != &o) {
    release();
    device_ = std::exchange(o.device_, VK_NULL_HANDLE);
    view_ = std::exchange(o.view_, VK_NULL_HANDLE);
  }
  return *this;
}

void TexelView::release() {
  if (view_) vkDestroyBufferView(device_, view_, nullptr);
  view_ = VK_NULL_HANDLE;
}

}  // namespace raio::vk
