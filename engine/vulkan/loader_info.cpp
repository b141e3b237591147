#include "loader_info.h"

#include <vulkan/vulkan.h>

namespace raio::vk {

std::string loader_version() {
  auto enumerate = reinterpret_cast<PFN_vkEnumerateInstanceVersion>(
      vkGetInstanceProcAddr(nullptr, "vkEnumerateInstanceVersion"));
  if (!enumerate) return "1.0";
  std::uint32_t v = 0;
  if (enumerate(&v) != VK_SUCCESS) return "unknown";
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

}  // namespace raio::vk
