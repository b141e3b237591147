#include "graph_recorder.h"

#include <algorithm>

#include "barriers.h"
#include "engine/error.h"
#include "pipelines.h"
#include "shared/bindings.h"
#include "timestamps.h"

namespace raio::vk {
namespace {

// Every barrier covers the indirect-argument stage too: dispatch arguments are buffers like
// any other here, written by one pass and consumed by the dispatch of a later one.
constexpr VkPipelineStageFlags kStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT;
constexpr VkAccessFlags kShaderRW = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;

// The graph's hazards before pass p as buffer barriers, one per buffer: the earlier pass's
// writes (none for write-after-read, an execution dependency) made visible to how this pass
// uses the buffer.
std::vector<VkBufferMemoryBarrier> graph_barriers(const RecordTarget& t, const FrameGraph& g, PassId p) {
  std::vector<VkBufferMemoryBarrier> out;
  for (const Barrier& br : g.barriers_before(p)) {
    const VkAccessFlags src = br.hazard == Barrier::Hazard::write_after_read ? 0 : VK_ACCESS_SHADER_WRITE_BIT;
    VkAccessFlags dst = 0;
    for (const Use& u : g.pass(p).uses)
      if (u.buffer == br.buffer) dst |= access_flags(u.access);
    const VkBuffer vb = t.physical.at(br.buffer);
    auto it = std::find_if(out.begin(), out.end(), [&](const VkBufferMemoryBarrier& b) { return b.buffer == vb; });
    if (it == out.end()) {
      out.push_back(buffer_barrier(vb, src, dst));
    } else {
      it->srcAccessMask |= src;
      it->dstAccessMask |= dst;
    }
  }
  return out;
}

void pipeline_barrier(VkCommandBuffer cmd, const std::vector<VkBufferMemoryBarrier>& bbs) {
  if (bbs.empty()) return;
  vkCmdPipelineBarrier(cmd, kStages, kStages, 0, 0, nullptr, static_cast<std::uint32_t>(bbs.size()), bbs.data(), 0,
                       nullptr);
}

// Between samples the graph starts over: its first passes overwrite queues the last ones
// read. One global barrier orders the whole previous sample before the next.
void sample_barrier(VkCommandBuffer cmd) {
  VkMemoryBarrier mb{};
  mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = kShaderRW | VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  vkCmdPipelineBarrier(cmd, kStages, kStages, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

struct Push {
  gpu::FrameParams fp;
  gpu::PassParams pass;
};
static_assert(sizeof(Push) == 96);

}  // namespace

VkAccessFlags access_flags(Access a) {
  switch (a) {
    case Access::read: return VK_ACCESS_SHADER_READ_BIT;
    case Access::write: return VK_ACCESS_SHADER_WRITE_BIT;
    case Access::read_write:
    case Access::append: return kShaderRW;
    case Access::indirect: return VK_ACCESS_INDIRECT_COMMAND_READ_BIT;
  }
  return 0;
}

namespace {
SpecKey key_of(const FrameGraph& g, PassId pid, std::uint32_t spec_flags, std::uint32_t light_count) {
  const Use* out_queue = g.use_at(pid, gpu::RAIO_BIND_RAYS_OUT);
  return {kernel_name(g.pass(pid).kernel), spec_flags, light_count, out_queue && writes(out_queue->access)};
}
}  // namespace

std::vector<SpecKey> pipeline_keys(const RenderGraph& rg, std::uint32_t spec_flags, std::uint32_t light_count) {
  std::vector<SpecKey> out;
  for (PassId pid : rg.graph.order()) {
    const SpecKey k = key_of(rg.graph, pid, spec_flags, light_count);
    bool seen = false;
    for (const SpecKey& o : out) seen = seen || !(o < k || k < o);
    if (!seen) out.push_back(k);
  }
  return out;
}

std::uint32_t stamps_needed(const RenderGraph& rg, std::uint32_t samples) {
  return 1 + samples * static_cast<std::uint32_t>(rg.graph.order().size());
}

RecordedTile record_graph(const RecordTarget& t, const RenderGraph& rg, const gpu::FrameParams& fp,
                          std::uint32_t samples) {
  const FrameGraph& g = rg.graph;
  VkCommandBuffer cmd = t.cmd;
  RecordedTile out;
  out.stamp_count = stamps_needed(rg, samples);
  const std::uint32_t groups = (fp.tile_pixels + gpu::RAIO_WORKGROUP_SIZE - 1) / gpu::RAIO_WORKGROUP_SIZE;
  const std::uint32_t tile_width = fp.tile_width ? fp.tile_width : fp.width;
  const std::uint32_t row_pairs = fp.tile_pixels / tile_width / 2;

  t.stamps->reset(cmd, out.stamp_count);
  // Zeroed buffers (queue counts and the tile's totals) start at zero.
  std::vector<VkBufferMemoryBarrier> zeroed;
  for (BufferId b = 0; b < g.buffer_count(); ++b)
    if (g.buffer(b).zeroed) {
      vkCmdFillBuffer(cmd, t.physical.at(b), 0, VK_WHOLE_SIZE, 0);
      zeroed.push_back(buffer_barrier(t.physical.at(b), VK_ACCESS_TRANSFER_WRITE_BIT, kShaderRW));
    }
  if (!zeroed.empty())
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, kStages, 0, 0, nullptr, std::uint32_t(zeroed.size()),
                         zeroed.data(), 0, nullptr);
  t.stamps->stamp(cmd, 0);
  std::uint32_t stamp = 1;
  VkDescriptorSet bound = VK_NULL_HANDLE;

  for (std::uint32_t s = 0; s < samples; ++s) {
    Push push{};
    push.fp = fp;
    push.fp.sample_index = fp.sample_index + s;
    if (s > 0) sample_barrier(cmd);
    for (PassId pid : g.order()) {
      const PassDecl& p = g.pass(pid);
      pipeline_barrier(cmd, graph_barriers(t, g, pid));
      if (t.pass_sets.at(pid) != bound) {
        bound = t.pass_sets[pid];
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, t.pipelines->layout(), 0, 1, &bound, 0, nullptr);
      }
      const Use* aov = g.use_at(pid, gpu::RAIO_BIND_AOV);
      push.pass = {p.bounce, aov && writes(aov->access) ? 1u : 0u,
                   row_pairs / std::max<std::uint32_t>(t.dispatch_ranges, 1), 0u};
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, t.pipelines->get(key_of(g, pid, t.spec_flags, fp.light_count)));
      vkCmdPushConstants(cmd, t.pipelines->layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
      switch (p.dispatch) {
        case Dispatch::tile_pixels: vkCmdDispatch(cmd, groups, 1, 1); break;
        case Dispatch::single: vkCmdDispatch(cmd, 1, 1, 1); break;
        case Dispatch::indirect: {
          VkBuffer args = VK_NULL_HANDLE;
          for (const Use& u : p.uses)
            if (u.access == Access::indirect) args = t.physical.at(u.buffer);
          vkCmdDispatchIndirect(cmd, args, VkDeviceSize(p.bounce) * sizeof(VkDispatchIndirectCommand));
          break;
        }
      }
      t.stamps->stamp(cmd, stamp++);
      out.stamp_pass.push_back(pid);
    }
  }
  // The host reads the counters (and later the film) after the fence.
  VkMemoryBarrier mb{};
  mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, kStages, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  return out;
}

}  // namespace raio::vk
