#include "context.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "engine/error.h"
#include "vk_check.h"

namespace raio::vk {
namespace {

std::string type_name(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

std::string version_text(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// On the error's one line: " devices are [0] name (type); [1] ...".
std::string device_list_text(const std::vector<DeviceInfo>& devices) {
  std::string s;
  for (const auto& d : devices) {
    s += (s.empty() ? " devices are [" : "; [") + std::to_string(d.index) + "] " + d.name + " (" + d.type + ")";
    if (!d.usable()) s += ": unusable, " + d.why_unusable();
  }
  return s.empty() ? " (none)" : s;
}

}  // namespace

bool DeviceInfo::usable() const { return why_unusable().empty(); }

std::string DeviceInfo::why_unusable() const {
  if (VK_API_VERSION_MAJOR(api_version_raw) == 1 && VK_API_VERSION_MINOR(api_version_raw) < 2)
    return "needs Vulkan 1.2, has " + api_version;
  if (!has_compute_queue) return "no compute queue";
  if (!scalar_block_layout) return "no scalarBlockLayout";
  if (!subgroup_arithmetic) return "no subgroup arithmetic in compute";
  return {};
}

std::uint32_t compute_queue_family(VkPhysicalDevice phys) {
  std::uint32_t n = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(phys, &n, nullptr);
  std::vector<VkQueueFamilyProperties> families(n);
  vkGetPhysicalDeviceQueueFamilyProperties(phys, &n, families.data());
  std::uint32_t best = UINT32_MAX;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT)) continue;
    if (best == UINT32_MAX || (families[best].timestampValidBits == 0 && families[i].timestampValidBits > 0)) best = i;
  }
  return best;
}

DeviceInfo describe(VkPhysicalDevice phys, std::uint32_t index) {
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  subgroup.pNext = &driver;
  VkPhysicalDeviceProperties2 props{};
  props.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  props.pNext = &subgroup;
  vkGetPhysicalDeviceProperties2(phys, &props);
  const VkPhysicalDeviceProperties& p = props.properties;
  const bool v12 = VK_API_VERSION_MAJOR(p.apiVersion) > 1 || VK_API_VERSION_MINOR(p.apiVersion) >= 2;

  DeviceInfo d;
  d.index = index;
  d.name = p.deviceName;
  d.type = type_name(p.deviceType);
  d.api_version_raw = p.apiVersion;
  d.api_version = version_text(p.apiVersion);
  d.driver = v12 ? std::string(driver.driverName) + ": " + driver.driverInfo : "driver " + std::to_string(p.driverVersion);
  d.vendor_id = p.vendorID;
  d.device_id = p.deviceID;
  d.max_storage_buffer_range = p.limits.maxStorageBufferRange;
  d.max_uniform_buffer_range = p.limits.maxUniformBufferRange;
  d.max_push_constants = p.limits.maxPushConstantsSize;
  d.max_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;
  for (int i = 0; i < 3; ++i) d.max_workgroup_count[i] = p.limits.maxComputeWorkGroupCount[i];
  d.max_shared_memory = p.limits.maxComputeSharedMemorySize;
  d.subgroup_size = subgroup.subgroupSize;
  d.subgroup_arithmetic = (subgroup.supportedStages & VK_SHADER_STAGE_COMPUTE_BIT) &&
                          (subgroup.supportedOperations & VK_SUBGROUP_FEATURE_ARITHMETIC_BIT);
  d.timestamp_period_ns = p.limits.timestampPeriod;

  std::uint32_t family = compute_queue_family(phys);
  d.has_compute_queue = family != UINT32_MAX;
  if (d.has_compute_queue) {
    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(phys, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(phys, &n, families.data());
    d.timestamp_valid_bits = families[family].timestampValidBits;
  }
  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(phys, &mem);
  for (std::uint32_t h = 0; h < mem.memoryHeapCount; ++h)
    if (mem.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      d.device_local_bytes = std::max<std::uint64_t>(d.device_local_bytes, mem.memoryHeaps[h].size);

  if (v12) {
    VkPhysicalDeviceVulkan12Features f12{};
    f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    VkPhysicalDeviceFeatures2 f{};
    f.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    f.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(phys, &f);
    d.scalar_block_layout = f12.scalarBlockLayout == VK_TRUE;
  }
  return d;
}

std::uint32_t choose_device(const std::vector<DeviceInfo>& devices, const std::string& spec) {
  if (devices.empty()) throw Error("vulkan", "no Vulkan device: the loader found no physical device");
  if (spec.empty()) {
    for (const char* type : {"discrete", "integrated"})
      for (const auto& d : devices)
        if (d.type == type && d.usable()) return d.index;
    for (const auto& d : devices)
      if (d.usable()) return d.index;
    throw Error("vulkan", "no usable Vulkan device;" + device_list_text(devices));
  }
  std::uint32_t index = 0;
  auto [end, ec] = std::from_chars(spec.data(), spec.data() + spec.size(), index);
  const DeviceInfo* pick = nullptr;
  if (ec == std::errc() && end == spec.data() + spec.size()) {
    for (const auto& d : devices)
      if (d.index == index) pick = &d;
    if (!pick) throw Error("--device", "no Vulkan device " + spec + ";" + device_list_text(devices));
  } else {
    for (const auto& d : devices)
      if (lower(d.name).find(lower(spec)) != std::string::npos) {
        pick = &d;
        break;
      }
    if (!pick) throw Error("--device", "no Vulkan device named like '" + spec + "';" + device_list_text(devices));
  }
  if (!pick->usable()) throw Error("--device", pick->name + " cannot run raio: " + pick->why_unusable());
  return pick->index;
}

Context::Context(const std::string& device_spec, bool validation, const std::vector<const char*>& instance_extensions,
                 const std::vector<const char*>& device_extensions)
    : instance_(validation, instance_extensions), validation_(validation) {
  auto phys = instance_.physical_devices();
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < phys.size(); ++i) infos.push_back(describe(phys[i], i));
  const std::uint32_t index = choose_device(infos, device_spec);
  phys_ = phys[index];
  info_ = infos[index];
  vkGetPhysicalDeviceProperties(phys_, &props_);
  vkGetPhysicalDeviceMemoryProperties(phys_, &memory_);
  family_ = compute_queue_family(phys_);

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{};
  qci.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  qci.queueFamilyIndex = family_;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkPhysicalDeviceVulkan12Features f12{};
  f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
  f12.scalarBlockLayout = VK_TRUE;
  VkPhysicalDeviceFeatures2 features{};
  features.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
  features.pNext = &f12;
  VkDeviceCreateInfo dci{};
  dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  dci.pNext = &features;
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  dci.enabledExtensionCount = static_cast<std::uint32_t>(device_extensions.size());
  dci.ppEnabledExtensionNames = device_extensions.data();
  RAIO_VK_CHECK(vkCreateDevice(phys_, &dci, nullptr, &device_));
  vkGetDeviceQueue(device_, family_, 0, &queue_);
}

void Context::submit(const VkSubmitInfo& info, VkFence fence) const {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  RAIO_VK_CHECK(vkQueueSubmit(queue_, 1, &info, fence));
}

Context::~Context() {
  if (device_) {
    vkDeviceWaitIdle(device_);
    vkDestroyDevice(device_, nullptr);
  }
}

}  // namespace raio::vk
