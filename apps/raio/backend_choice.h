// --backend LIST -> the devices it names (engine/device_list.h has the syntax), each made once,
// with the reason when auto chose them; and the scheduler's options (balancing, and for tests
// the faults RAIO_INJECT_FAULT asks for).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "engine/backend.h"
#include "engine/tile_scheduler.h"

namespace raio::vk {
class Context;
}

namespace raio::app {

struct BackendRequest {
  std::string backend = "auto";  // a device list: cpu, vulkan, vulkan:INDEX, vulkan:NAME, all, auto
  int threads = 0;               // the CPU device's threads (0: all hardware threads)
  std::size_t cpu_batch = 0;     // 0: the CPU backend's default
  std::string device;            // the default Vulkan device (`vulkan`): index or name
  bool validation = false;
};

// The devices a list names, by Backend::id ("cpu", "vulkan:0"), the CPU first. Throws
// raio::Error("--backend", ...) naming the item that cannot be resolved: unknown or empty
// items, a Vulkan index or name that matches no device, one device named twice.
struct DevicePlan {
  std::vector<std::string> ids;
  std::string reason;  // why auto chose them; empty when asked for explicitly
};
DevicePlan plan_devices(const BackendRequest& request);

// One device of a plan. shared: a Vulkan context to render on when it is that device (the
// preview's presenter); may be null.
std::unique_ptr<Backend> make_device(const std::string& id, const BackendRequest& request,
                                     const std::shared_ptr<vk::Context>& shared = {});

struct DeviceSet {
  std::vector<std::unique_ptr<Backend>> devices;
  std::string reason;
  std::vector<Backend*> pointers() const;
};
DeviceSet make_devices(const BackendRequest& request);

struct BackendChoice {
  std::unique_ptr<Backend> backend;
  std::string reason;
};
// Exactly one device (raio-view's per-device choice).
BackendChoice choose_backend(const BackendRequest& request);

// --balance, plus RAIO_INJECT_FAULT=ID@N[,ID@resolve...] (tests: device ID fails at its tile
// after N, or at its first resolve).
SchedulerOptions scheduler_options(const std::string& balance);

// Validation messages seen so far (0 without Vulkan).
std::size_t validation_messages();

}  // namespace raio::app
