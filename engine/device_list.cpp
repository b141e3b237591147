#include "device_list.h"

#include "error.h"

namespace raio {

std::vector<DeviceRequest> parse_device_list(const std::string& text) {
  const std::string known = " (cpu, vulkan, vulkan:INDEX, vulkan:NAME, all, auto)";
  if (text.empty()) throw Error("--backend", "no device given" + known);
  std::vector<DeviceRequest> out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = text.find(',', at);
    const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    DeviceRequest r;
    r.text = item;
    if (item.empty()) throw Error("--backend", "'" + text + "' has an empty item" + known);
    if (item == "cpu") {
      r.kind = DeviceRequest::Kind::cpu;
    } else if (item == "vulkan") {
      r.kind = DeviceRequest::Kind::vulkan;
    } else if (item.rfind("vulkan:", 0) == 0) {
      r.kind = DeviceRequest::Kind::vulkan;
      r.vulkan = item.substr(7);
      if (r.vulkan.empty()) throw Error("--backend", "'" + item + "': name a device index or name after 'vulkan:'");
    } else if (item == "all") {
      r.kind = DeviceRequest::Kind::all;
    } else if (item == "auto") {
      r.kind = DeviceRequest::Kind::automatic;
    } else {
      throw Error("--backend", "unknown device '" + item + "'" + known);
    }
    for (const DeviceRequest& o : out)
      if (r.kind == DeviceRequest::Kind::cpu && o.kind == DeviceRequest::Kind::cpu)
        throw Error("--backend", "'" + text + "' names the cpu twice (its threads are --threads)");
    out.push_back(r);
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (out.size() > 1)
    for (const DeviceRequest& r : out)
      if (r.kind == DeviceRequest::Kind::all || r.kind == DeviceRequest::Kind::automatic)
        throw Error("--backend", "'" + r.text + "' stands alone, not in a list ('" + text + "')");
  return out;
}

bool has_cpu(const std::vector<DeviceRequest>& list) {
  for (const DeviceRequest& r : list)
    if (r.kind == DeviceRequest::Kind::cpu || r.kind == DeviceRequest::Kind::all) return true;
  return false;
}

std::string device_list_label(const std::vector<DeviceRequest>& list, int threads) {
  std::string out;
  for (const DeviceRequest& r : list) {
    std::string item = r.text;
    if (r.kind == DeviceRequest::Kind::cpu || r.kind == DeviceRequest::Kind::all) item += "-" + std::to_string(threads) + "t";
    out += (out.empty() ? "" : "+") + item;
  }
  return out;
}

}  // namespace raio
