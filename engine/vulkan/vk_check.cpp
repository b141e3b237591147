#include "vk_check.h"

#include <string>

#include "engine/error.h"

namespace raio::vk {

const char* result_name(VkResult r) {
  switch (r) {
#define RAIO_CASE(x) \
  case x: return #x;
    RAIO_CASE(VK_SUCCESS)
    RAIO_CASE(VK_NOT_READY)
    RAIO_CASE(VK_TIMEOUT)
    RAIO_CASE(VK_INCOMPLETE)
    RAIO_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    RAIO_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    RAIO_CASE(VK_ERROR_INITIALIZATION_FAILED)
    RAIO_CASE(VK_ERROR_DEVICE_LOST)
    RAIO_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    RAIO_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    RAIO_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    RAIO_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    RAIO_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    RAIO_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    RAIO_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    RAIO_CASE(VK_ERROR_FRAGMENTED_POOL)
    RAIO_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    RAIO_CASE(VK_ERROR_INVALID_SHADER_NV)
    RAIO_CASE(VK_ERROR_UNKNOWN)
#undef RAIO_CASE
    default: return "VkResult (unnamed)";
  }
}

void throw_vk_error(const char* call, VkResult r, const char* file, int line) {
  // Name the function, not its argument list: "vkCreateDevice(phys, &info, ...)" -> "vkCreateDevice".
  std::string name(call);
  if (auto paren = name.find('('); paren != std::string::npos) name.resize(paren);
  std::string where(file);
  if (auto pos = where.rfind("engine/"); pos != std::string::npos) where = where.substr(pos);
  throw Error("vulkan", name + " failed: " + result_name(r) + " (" + std::to_string(static_cast<int>(r)) + ") at " +
                            where + ":" + std::to_string(line));
}

}  // namespace raio::vk
