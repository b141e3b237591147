// Device enumeration for `raio info` and --backend auto: a throwaway instance, no validation.
#include "context.h"
#include "engine/error.h"
#include "vulkan_backend.h"

namespace raio::vk {

std::vector<DeviceInfo> list_devices() {
  try {
    Instance instance(false);
    std::vector<DeviceInfo> out;
    auto phys = instance.physical_devices();
    for (std::uint32_t i = 0; i < phys.size(); ++i) out.push_back(describe(phys[i], i));
    return out;
  } catch (const Error&) {
    return {};  // no loader or no driver: no devices
  }
}

bool hardware_gpu_present() {
  for (const auto& d : list_devices())
    if ((d.type == "discrete" || d.type == "integrated") && d.usable()) return true;
  return false;
}

}  // namespace raio::vk
