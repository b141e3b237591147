// `--version`: the first line names the version and commit (raio-farm compares it between
// client and workers); the others say how this binary was built and what it runs on.
#pragma once
#include <string>

namespace raio::app {

// "PROGRAM 0.1.0 (git REV)"
std::string version_line(const std::string& program);
// version_line, then build type and compiler, the CPU and its SIMD path, the Vulkan loader
// and each device's driver.
std::string version_text(const std::string& program);

}  // namespace raio::app
