// raio info: every Vulkan device the loader reports, with the limits that decide tiling and
// dispatch, and the CPU the CPU backend would use.
#include "info_command.h"

#include <cstdio>

#include "cpu/cpu_backend.h"
#include "log.h"
#ifdef RAIO_HAS_VULKAN
#include "engine/vulkan/vulkan_backend.h"
#endif

namespace raio::app {
namespace {

void print_devices() {
#ifdef RAIO_HAS_VULKAN
  const auto devices = vk::list_devices();
  if (devices.empty()) std::printf("vulkan: no device (no loader, no driver, or no physical device)\n");
  for (const auto& d : devices) {
    std::printf("vulkan device %u: %s\n", d.index, d.name.c_str());
    std::printf("  type %s, driver %s, Vulkan %s, vendor 0x%04x device 0x%04x\n", d.type.c_str(), d.driver.c_str(),
                d.api_version.c_str(), d.vendor_id, d.device_id);
    std::printf("  maxStorageBufferRange %llu MiB, maxUniformBufferRange %llu KiB, push constants %u B\n",
                (unsigned long long)(d.max_storage_buffer_range >> 20),
                (unsigned long long)(d.max_uniform_buffer_range >> 10), d.max_push_constants);
    std::printf("  workgroup: %u invocations, %u x %u x %u groups, %u KiB shared; subgroup %u%s\n",
                d.max_workgroup_invocations, d.max_workgroup_count[0], d.max_workgroup_count[1],
                d.max_workgroup_count[2], d.max_shared_memory >> 10, d.subgroup_size,
                d.subgroup_arithmetic ? " (arithmetic)" : "");
    std::printf("  timestamps: period %.3g ns, %u valid bits; device-local heap %llu MiB\n", d.timestamp_period_ns,
                d.timestamp_valid_bits, (unsigned long long)(d.device_local_bytes >> 20));
    std::printf("  %s\n", d.usable() ? "usable by raio" : ("not usable: " + d.why_unusable()).c_str());
  }
  std::printf("hardware GPU present: %s (--backend auto %s)\n", vk::hardware_gpu_present() ? "yes" : "no",
              vk::hardware_gpu_present() ? "uses Vulkan" : "uses the CPU");
#else
  std::printf("vulkan: not in this build\n");
#endif
}

}  // namespace

void add_info_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("info", "List the Vulkan devices and the CPU");
  add_log_options(*cmd);
  cmd->callback([] {
    print_devices();
    std::printf("cpu: %s\n", cpu::cpu_description().c_str());
  });
}

}  // namespace raio::app
