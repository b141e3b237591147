// The Vulkan loader this process runs with, for --version and reports.
#pragma once
#include <string>

namespace raio::vk {

// "1.3.239" (vkEnumerateInstanceVersion; a 1.0 loader has no such call and says "1.0").
std::string loader_version();

}  // namespace raio::vk
