// Which SIMD form the CPU backend's traversal and shading take on this CPU (chosen at run time,
// see cpu_intersect.h and cpu_shade.h), in words for --version and reports.
#include "cpu_backend.h"
#include "cpu_intersect.h"

namespace raio::cpu {

std::string simd_path() {
  if (cpu_has_avx512()) return "AVX-512 (16-ray packets over 8-wide nodes, 16-item shading)";
  if (cpu_has_avx2()) return "AVX2 (8-wide nodes, 8-ray packets, 8-item shading)";
  return "SSE2 (4-wide nodes)";
}

}  // namespace raio::cpu
