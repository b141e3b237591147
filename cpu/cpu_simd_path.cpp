// Which SIMD form the CPU backend's traversal takes on this CPU (chosen at run time, see
// cpu_intersect.h), in words for --version and reports.
#include "cpu_backend.h"
#include "cpu_intersect.h"

namespace raio::cpu {

std::string simd_path() {
  if (cpu_has_avx2()) return "AVX2 (8-wide nodes, 8-ray packets)";
  return "SSE2 (4-wide nodes)";
}

}  // namespace raio::cpu
