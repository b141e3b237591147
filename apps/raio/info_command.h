#pragma once
#include <CLI/CLI.hpp>

namespace raio::app {
// Registers `raio info`: every Vulkan device and the CPU.
void add_info_command(CLI::App& app);
}
