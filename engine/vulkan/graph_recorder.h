// The Vulkan executor of the frame graph: records every pass of one tile, for a run of
// samples, into one command buffer, working from the passes' declarations alone. Each pass is
// one compute dispatch (over the tile's pixels, a single invocation, or indirect from the
// buffer it declares as dispatch arguments); the barriers before it are the graph's hazards
// with access masks from the uses on both sides; a timestamp follows each pass. Buffers the
// graph marks zeroed start each submit at zero. Nothing here waits for the device: the caller
// submits once and reads back once.
#pragma once
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "engine/frame_plan.h"
#include "shared/layout.h"

namespace raio::vk {

class Pipelines;
class TimestampPool;

struct RecordTarget {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  Pipelines* pipelines = nullptr;
  const TimestampPool* stamps = nullptr;
  std::vector<VkDescriptorSet> pass_sets;  // by PassId: the pass's buffers at their bindings
  std::vector<VkBuffer> physical;          // VkBuffer of each graph BufferId
  std::uint32_t spec_flags = 0;            // fp.flags as the pipelines are specialized
  std::uint32_t dispatch_ranges = 1;       // the device profile's
};

struct RecordedTile {
  std::uint32_t stamp_count = 0;    // stamp 0 opens, stamp i closes stamp_pass[i - 1]
  std::vector<PassId> stamp_pass;
};

// Timestamps a run of `samples` samples needs.
std::uint32_t stamps_needed(const RenderGraph& rg, std::uint32_t samples);

RecordedTile record_graph(const RecordTarget& t, const RenderGraph& rg, const gpu::FrameParams& fp,
                          std::uint32_t samples);

// The pipelines record_graph binds for this graph (to compile them ahead of the first tile).
struct SpecKey;
std::vector<SpecKey> pipeline_keys(const RenderGraph& rg, std::uint32_t spec_flags, std::uint32_t light_count);

// Vulkan access of a declared use (the recorder's barriers, the backend's buffer usages).
VkAccessFlags access_flags(Access a);

}  // namespace raio::vk
