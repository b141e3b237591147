#include "info_command.h"

#include <cstdio>

#include "cpu/cpu_backend.h"

namespace raio::app {

void add_info_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("info", "List the Vulkan devices and the CPU");
  cmd->callback([] { std::printf("cpu: %s\n", cpu::cpu_description().c_str()); });
}

}  // namespace raio::app
