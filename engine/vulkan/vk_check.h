// Every Vulkan call that returns a VkResult goes through RAIO_VK_CHECK, so a failure names the
// call, the result and the source line instead of surfacing later as a wrong image.
#pragma once
#include <vulkan/vulkan.h>

namespace raio::vk {

const char* result_name(VkResult r);
// Throws raio::Error("vulkan", "<call> failed: <result> (<file>:<line>)").
[[noreturn]] void throw_vk_error(const char* call, VkResult r, const char* file, int line);

}  // namespace raio::vk

#define RAIO_VK_CHECK(call)                                                      \
  do {                                                                           \
    const VkResult raio_vk_result_ = (call);                                     \
    if (raio_vk_result_ != VK_SUCCESS)                                           \
      ::raio::vk::throw_vk_error(#call, raio_vk_result_, __FILE__, __LINE__);    \
  } while (0)
