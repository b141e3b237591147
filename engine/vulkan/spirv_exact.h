// Makes a SPIR-V module's float arithmetic exact in the sense of GLSL `precise`: every
// add, subtract, multiply, divide, negate, dot and vector-scale result gets the NoContraction
// decoration, so a driver (lavapipe's LLVM JIT, any GPU compiler) may not fuse a*b+c into an
// FMA. The CPU side is built with -ffp-contract=off; with this both backends round every
// operation alike and images agree to the last bit wherever the math itself is the same.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

namespace raio::vk {

std::vector<std::uint32_t> without_contraction(std::span<const std::uint32_t> spirv);

}  // namespace raio::vk
