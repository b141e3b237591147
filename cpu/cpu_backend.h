// The CPU backend: the frame graph's passes as oneTBB loops over cache-sized batches of one
// tile. Each batch runs every pass in graph order while its queues sit in L2 (the fused form
// of the stream stages, see docs/design-notes.md), and each pass is timed per batch.
#pragma once
#include <memory>
#include <string>

#include "engine/backend.h"

namespace raio::cpu {

// Pixels per batch: rays, hits and shadow rays of one batch stay within a 256 KiB L2.
inline constexpr std::size_t kBatchPixels = 2048;

// threads <= 0: all hardware threads. batch_pixels as large as the tile runs each pass over the
// whole tile before the next (the plain stream schedule), for comparison.
std::unique_ptr<Backend> make_cpu_backend(int threads, std::size_t batch_pixels = kBatchPixels);

// "x86-64, AVX2" style summary of the CPU the backend runs on.
std::string cpu_description();
// The SIMD form the traversal takes on this CPU, e.g. "AVX2 (8-wide nodes, 8-ray packets)".
std::string simd_path();

}  // namespace raio::cpu
