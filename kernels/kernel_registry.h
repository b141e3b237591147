// SPIR-V of every kernel, embedded at build time, looked up by the .comp file's base name.
#pragma once
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace raio {
// Empty span when no kernel of that name was built.
std::span<const std::uint32_t> kernel_spirv(std::string_view name);
std::vector<std::string_view> kernel_names();
}  // namespace raio
