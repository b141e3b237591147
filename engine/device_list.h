// The --backend device list of raio render, profile and raio-view: a comma list of cpu,
// vulkan (the default Vulkan device, or --device's), vulkan:INDEX, vulkan:NAME, or alone all
// (the CPU and every Vulkan device) or auto (every hardware GPU, else the CPU). Syntax only:
// which Vulkan devices exist is the app's to resolve (apps/raio/backend_choice.h).
#pragma once
#include <string>
#include <vector>

namespace raio {

struct DeviceRequest {
  enum class Kind { cpu, vulkan, all, automatic };
  Kind kind = Kind::cpu;
  std::string vulkan;  // Kind::vulkan: "" the default device, else an index or a name
  std::string text;    // the item as written, for error messages
};

// Throws Error("--backend", ...) naming the item: an empty list or item, an unknown name,
// `vulkan:` with nothing after it, cpu twice, all or auto beside other items.
std::vector<DeviceRequest> parse_device_list(const std::string& text);

// "cpu-2t+vulkan:1" style label of a list, with the CPU's thread count (profile configurations).
std::string device_list_label(const std::vector<DeviceRequest>& list, int threads);
bool has_cpu(const std::vector<DeviceRequest>& list);

}  // namespace raio
