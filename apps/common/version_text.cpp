#include "version_text.h"

#include "cpu/cpu_backend.h"
#include "engine/version.h"
#ifdef RAIO_HAS_VULKAN
#include "engine/vulkan/loader_info.h"
#include "engine/vulkan/vulkan_backend.h"
#endif

namespace raio::app {

std::string version_line(const std::string& program) {
  return program + " " + version() + " (git " + git_revision() + ")";
}

std::string version_text(const std::string& program) {
  std::string s = version_line(program) + "\n";
  s += "build: " + build_type() + ", " + compiler() + ", C++20";
  if (!sanitizers().empty()) s += ", sanitizers " + sanitizers();
  s += "\n";
  s += "cpu: " + cpu::cpu_description() + "; traversal " + cpu::simd_path() + "\n";
#ifdef RAIO_HAS_VULKAN
  s += "vulkan: loader " + vk::loader_version();
  const auto devices = vk::list_devices();
  if (devices.empty()) s += "; no device (no driver, or none usable)";
  s += "\n";
  for (const auto& d : devices)
    s += "vulkan device " + std::to_string(d.index) + ": " + d.name + " (" + d.type + "), driver " + d.driver +
         ", Vulkan " + d.api_version + "\n";
#else
  s += "vulkan: not in this build\n";
#endif
  if (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

}  // namespace raio::app
