#include "spirv_exact.h"

#include <algorithm>

#include "engine/error.h"

namespace raio::vk {
namespace {

constexpr std::uint32_t kMagic = 0x07230203u;
constexpr std::uint32_t kOpDecorate = 71;
constexpr std::uint32_t kNoContraction = 42;
constexpr std::uint32_t kHeaderWords = 5;

bool is_float_arithmetic(std::uint32_t op) {
  switch (op) {
    case 127:  // OpFNegate
    case 129:  // OpFAdd
    case 131:  // OpFSub
    case 133:  // OpFMul
    case 136:  // OpFDiv
    case 137:  // OpFRem
    case 141:  // OpFMod
    case 142:  // OpVectorTimesScalar
    case 143:  // OpMatrixTimesScalar
    case 144:  // OpVectorTimesMatrix
    case 145:  // OpMatrixTimesVector
    case 146:  // OpMatrixTimesMatrix
    case 147:  // OpOuterProduct
    case 148:  // OpDot
      return true;
    default: return false;
  }
}

bool is_type_declaration(std::uint32_t op) { return op >= 19 && op <= 39; }  // OpTypeVoid .. OpTypeForwardPointer

}  // namespace

std::vector<std::uint32_t> without_contraction(std::span<const std::uint32_t> spirv) {
  if (spirv.size() < kHeaderWords || spirv[0] != kMagic) throw Error("vulkan", "not a SPIR-V module");
  std::vector<std::uint32_t> decorations;
  std::size_t insert_at = 0;
  for (std::size_t i = kHeaderWords; i < spirv.size();) {
    const std::uint32_t op = spirv[i] & 0xffffu;
    const std::uint32_t words = spirv[i] >> 16;
    if (words == 0 || i + words > spirv.size()) throw Error("vulkan", "malformed SPIR-V instruction stream");
    // Decorations belong before the first type declaration (the end of the annotation section).
    if (insert_at == 0 && is_type_declaration(op)) insert_at = i;
    if (is_float_arithmetic(op) && words >= 3) {
      decorations.push_back((3u << 16) | kOpDecorate);
      decorations.push_back(spirv[i + 2]);  // result id
      decorations.push_back(kNoContraction);
    }
    i += words;
  }
  if (insert_at == 0) return {spirv.begin(), spirv.end()};
  std::vector<std::uint32_t> out(spirv.begin(), spirv.begin() + std::ptrdiff_t(insert_at));
  out.insert(out.end(), decorations.begin(), decorations.end());
  out.insert(out.end(), spirv.begin() + std::ptrdiff_t(insert_at), spirv.end());
  return out;
}

}  // namespace raio::vk
