#include "backend_choice.h"

#include <charconv>
#include <cstdlib>

#include "cpu/cpu_backend.h"
#include "engine/device_list.h"
#include "engine/error.h"
#ifdef RAIO_HAS_VULKAN
#include "engine/vulkan/context.h"
#include "engine/vulkan/vulkan_backend.h"
#endif

namespace raio::app {

std::vector<Backend*> DeviceSet::pointers() const {
  std::vector<Backend*> out;
  for (const auto& d : devices) out.push_back(d.get());
  return out;
}

namespace {

std::unique_ptr<Backend> make_cpu(const BackendRequest& req) {
  return cpu::make_cpu_backend(req.threads, req.cpu_batch ? req.cpu_batch : cpu::kBatchPixels);
}

#ifdef RAIO_HAS_VULKAN
bool hardware(const vk::DeviceInfo& d) { return (d.type == "discrete" || d.type == "integrated") && d.usable(); }
#endif

}  // namespace

DevicePlan plan_devices(const BackendRequest& req) {
  const std::vector<DeviceRequest> list = parse_device_list(req.backend);
  DevicePlan out;
  std::vector<std::uint32_t> vulkan;  // device indices, in list order
  bool cpu = false;
#ifdef RAIO_HAS_VULKAN
  std::vector<vk::DeviceInfo> infos;
  bool listed = false;
  auto devices = [&]() -> const std::vector<vk::DeviceInfo>& {
    if (!listed) infos = vk::list_devices();
    listed = true;
    return infos;
  };
#endif
  for (const DeviceRequest& r : list) {
    switch (r.kind) {
      case DeviceRequest::Kind::cpu: cpu = true; break;
      case DeviceRequest::Kind::automatic: {
#ifdef RAIO_HAS_VULKAN
        // A software rasteriser such as lavapipe runs on the same cores as the CPU path,
        // slower: using it is a choice (vulkan, all), never the default.
        for (const auto& d : devices())
          if (hardware(d)) vulkan.push_back(d.index);
        if (!vulkan.empty()) {
          out.reason = "auto: " + std::to_string(vulkan.size()) + " hardware GPU" + (vulkan.size() > 1 ? "s" : "");
          break;
        }
        out.reason = "auto: no hardware GPU (a CPU-based Vulkan device is not used by default)";
#else
        out.reason = "auto: built without Vulkan";
#endif
        cpu = true;
        break;
      }
      case DeviceRequest::Kind::all:
        cpu = true;
#ifdef RAIO_HAS_VULKAN
        for (const auto& d : devices())
          if (d.usable()) vulkan.push_back(d.index);
#endif
        break;
      case DeviceRequest::Kind::vulkan: {
#ifdef RAIO_HAS_VULKAN
        std::uint32_t index = 0;
        if (r.vulkan.empty()) {
          index = vk::choose_device(devices(), req.device);  // its own errors name --device
        } else {
          try {
            index = vk::choose_device(devices(), r.vulkan);
          } catch (const Error& e) {
            std::string why = e.what();
            if (why.rfind(e.where() + ": ", 0) == 0) why = why.substr(e.where().size() + 2);
            throw Error("--backend", "'" + r.text + "': " + why);
          }
        }
        for (std::uint32_t k : vulkan)
          if (k == index)
            throw Error("--backend", "'" + req.backend + "' names Vulkan device " + std::to_string(index) + " (" +
                                         devices()[index].name + ") twice");
        vulkan.push_back(index);
#else
        throw Error("--backend", "'" + r.text + "': this build has no Vulkan backend");
#endif
        break;
      }
    }
  }
  if (cpu) out.ids.push_back("cpu");
  for (std::uint32_t index : vulkan) out.ids.push_back("vulkan:" + std::to_string(index));
  return out;
}

std::unique_ptr<Backend> make_device(const std::string& id, const BackendRequest& req,
                                     [[maybe_unused]] const std::shared_ptr<vk::Context>& shared) {
  if (id == "cpu") return make_cpu(req);
#ifdef RAIO_HAS_VULKAN
  if (id.rfind("vulkan:", 0) == 0) {
    vk::VulkanOptions o = vk::vulkan_options(id.substr(7), req.validation);
    if (shared && std::to_string(shared->info().index) == o.device) o.context = shared;
    return vk::make_vulkan_backend(o);
  }
#endif
  throw Error("--backend", "no device '" + id + "'");
}

DeviceSet make_devices(const BackendRequest& req) {
  const DevicePlan plan = plan_devices(req);
  DeviceSet out;
  out.reason = plan.reason;
  for (const std::string& id : plan.ids) out.devices.push_back(make_device(id, req));
  return out;
}

BackendChoice choose_backend(const BackendRequest& req) {
  DeviceSet set = make_devices(req);
  if (set.devices.size() != 1) throw Error("--backend", "'" + req.backend + "' names " + std::to_string(set.devices.size()) + " devices; one is needed here");
  return {std::move(set.devices.front()), set.reason};
}

SchedulerOptions scheduler_options(const std::string& balance) {
  SchedulerOptions o;
  o.balance = parse_balance(balance);
  const char* env = std::getenv("RAIO_INJECT_FAULT");
  if (!env || !*env) return o;
  const std::string text(env);
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = text.find(',', at);
    const std::string item = text.substr(at, comma == std::string::npos ? std::string::npos : comma - at);
    const std::size_t sign = item.rfind('@');
    if (sign == std::string::npos || sign == 0)
      throw Error("RAIO_INJECT_FAULT", "'" + item + "' is not DEVICE@TILES or DEVICE@resolve");
    FaultInjection f;
    f.device = item.substr(0, sign);
    const std::string when = item.substr(sign + 1);
    if (when == "resolve") {
      f.at_resolve = true;
    } else {
      auto [end, ec] = std::from_chars(when.data(), when.data() + when.size(), f.after_tiles);
      if (ec != std::errc() || end != when.data() + when.size())
        throw Error("RAIO_INJECT_FAULT", "'" + item + "' is not DEVICE@TILES or DEVICE@resolve");
    }
    o.faults.push_back(f);
    o.wait_for_ready = true;
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return o;
}

std::size_t validation_messages() {
#ifdef RAIO_HAS_VULKAN
  return vk::validation_message_count();
#else
  return 0;
#endif
}

}  // namespace raio::app
