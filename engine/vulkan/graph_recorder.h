// The Vulkan executor of the frame graph: records every pass of one tile, for a run of
// samples, into one command buffer. Each pass is one compute dispatch; the barriers before it
// come from FrameGraph::barriers_before(); bounces after the camera rays launch with
// vkCmdDispatchIndirect from counts the device itself wrote; a timestamp follows each pass.
// Nothing here waits for the device: the caller submits once and reads back once.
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
  // Descriptor set by ray-queue parity: set[p] binds rays_in = rays[p], rays_out = rays[1-p].
  VkDescriptorSet sets[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  std::vector<VkBuffer> physical;  // VkBuffer of each graph BufferId
  VkBuffer counters = VK_NULL_HANDLE;
  VkBuffer dispatch = VK_NULL_HANDLE;
  std::uint32_t spec_flags = 0;  // fp.flags as the pipelines are specialized
  std::uint32_t dispatch_ranges = 1;  // gpu::PassParams::dispatch_ranges
};

struct RecordedTile {
  std::uint32_t stamp_count = 0;    // stamp 0 opens, stamp i closes stamp_pass[i - 1]
  std::vector<PassId> stamp_pass;
};

// Timestamps a run of `samples` samples needs.
std::uint32_t stamps_needed(const RenderGraph& rg, std::uint32_t samples);

RecordedTile record_graph(const RecordTarget& t, const RenderGraph& rg, const gpu::FrameParams& fp,
                          std::uint32_t samples);

}  // namespace raio::vk
