// --backend auto|cpu|vulkan -> a Backend, with the reason for the choice.
#pragma once
#include <memory>
#include <string>

#include "engine/backend.h"

namespace raio::app {

struct BackendRequest {
  std::string backend = "auto";  // auto, cpu, vulkan
  int threads = 0;
  std::size_t cpu_batch = 0;  // 0: the CPU backend's default
  std::string device;  // Vulkan device index or name
  bool validation = false;
};

struct BackendChoice {
  std::unique_ptr<Backend> backend;
  std::string reason;  // why auto chose it; empty when asked for explicitly
};

// Throws raio::Error("--backend", ...) when the requested backend cannot be made.
BackendChoice choose_backend(const BackendRequest& request);

// Validation messages seen so far (0 without Vulkan).
std::size_t validation_messages();

}  // namespace raio::app
