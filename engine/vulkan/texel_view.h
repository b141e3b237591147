// A uniform texel buffer view (VK_FORMAT_R32G32B32A32_UINT) over a whole Buffer: how kernels
// read scene and wavefront records (see kernels/shared/bindings.h for why).
#pragma once
#include <vulkan/vulkan.h>

namespace raio::vk {

class Context;
class Buffer;

class TexelView {
 public:
  TexelView() = default;
  // The buffer needs VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT; its size is rounded down to
  // whole 16-byte texels. Throws if it holds more texels than maxTexelBufferElements.
  TexelView(const Context& ctx, const Buffer& buffer);
  // A view in another 32-bit-word format (VK_FORMAT_R32_UINT for the texel pool).
  TexelView(const Context& ctx, const Buffer& buffer, VkFormat format, VkDeviceSize texel_bytes);
  ~TexelView();
  TexelView(TexelView&& o) noexcept;
  TexelView& operator=(TexelView&& o) noexcept;
  TexelView(const TexelView&) = delete;
  TexelView& operator=(const TexelView&) = delete;

  VkBufferView get() const { return view_; }

 private:
  void release();
  VkDevice device_ = VK_NULL_HANDLE;
  VkBufferView view_ = VK_NULL_HANDLE;
};

}  // namespace raio::vk
