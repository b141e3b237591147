#include "graph_recorder.h"

#include <algorithm>
#include <array>

#include "barriers.h"
#include "engine/error.h"
#include "pipelines.h"
#include "shared/bindings.h"
#include "timestamps.h"

namespace raio::vk {
namespace {

// Every barrier covers the indirect-argument stage too: the dispatch arguments one bounce's
// passes read are rewritten by the next bounce's bookkeeping kernel.
constexpr VkPipelineStageFlags kStages = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT;
constexpr VkAccessFlags kShaderRW = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;

bool contains(const std::vector<BufferId>& v, BufferId b) { return std::find(v.begin(), v.end(), b) != v.end(); }

// The graph's hazards before pass p as buffer barriers, one per buffer. The counter buffer
// rides along with every one: the queue-consuming passes all read it and shade appends to it.
std::vector<VkBufferMemoryBarrier> graph_barriers(const RecordTarget& t, const FrameGraph& g, PassId p) {
  std::vector<VkBufferMemoryBarrier> out;
  const PassDecl& pass = g.pass(p);
  for (const Barrier& br : g.barriers_before(p)) {
    VkAccessFlags src = 0, dst = 0;
    switch (br.hazard) {
      case Barrier::Hazard::read_after_write:
        src = VK_ACCESS_SHADER_WRITE_BIT;
        dst = VK_ACCESS_SHADER_READ_BIT | (contains(pass.writes, br.buffer) ? VK_ACCESS_SHADER_WRITE_BIT : 0);
        break;
      case Barrier::Hazard::write_after_write:
        src = VK_ACCESS_SHADER_WRITE_BIT;
        dst = kShaderRW;
        break;
      case Barrier::Hazard::write_after_read:  // an execution dependency is enough
        dst = VK_ACCESS_SHADER_WRITE_BIT;
        break;
    }
    VkBuffer vb = t.physical.at(br.buffer);
    auto it = std::find_if(out.begin(), out.end(), [&](const VkBufferMemoryBarrier& b) { return b.buffer == vb; });
    if (it == out.end()) {
      out.push_back(buffer_barrier(vb, src, dst));
    } else {
      it->srcAccessMask |= src;
      it->dstAccessMask |= dst;
    }
  }
  if (!out.empty()) out.push_back(buffer_barrier(t.counters, VK_ACCESS_SHADER_WRITE_BIT, kShaderRW));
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

bool consumes_queue(Kernel k) { return k == Kernel::intersect || k == Kernel::shade || k == Kernel::occlude; }

int parity(const RenderGraph& rg, const PassDecl& p) {
  BufferId q = p.items_from;
  if (p.kernel == Kernel::raygen && !p.writes.empty()) q = p.writes[0];
  return (q != kNoBuffer && q == rg.rays[1]) ? 1 : 0;
}

struct Push {
  gpu::FrameParams fp;
  gpu::PassParams pass;
};
static_assert(sizeof(Push) == 96);

}  // namespace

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

  t.stamps->reset(cmd, out.stamp_count);
  // Queue counts and the tile's totals start at zero.
  vkCmdFillBuffer(cmd, t.counters, 0, VK_WHOLE_SIZE, 0);
  {
    VkBufferMemoryBarrier bb = buffer_barrier(t.counters, VK_ACCESS_TRANSFER_WRITE_BIT, kShaderRW);
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, kStages, 0, 0, nullptr, 1, &bb, 0, nullptr);
  }
  t.stamps->stamp(cmd, 0);
  std::uint32_t stamp = 1;
  int bound_set = -1;

  for (std::uint32_t s = 0; s < samples; ++s) {
    Push push{};
    push.fp = fp;
    push.fp.sample_index = fp.sample_index + s;
    if (s > 0) sample_barrier(cmd);
    std::array<bool, gpu::RAIO_MAX_TRACKED_BOUNCES> prepared{};
    for (PassId pid : g.order()) {
      const PassDecl& p = g.pass(pid);
      if (p.bounce >= gpu::RAIO_MAX_TRACKED_BOUNCES - 1)
        throw Error("vulkan", "pass " + p.name + ": more bounces than the counter buffer tracks");
      pipeline_barrier(cmd, graph_barriers(t, g, pid));
      const int par = parity(rg, p);
      if (par != bound_set) {
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, t.pipelines->layout(), 0, 1, &t.sets[par], 0,
                                nullptr);
        bound_set = par;
      }
      push.pass = {p.bounce, contains(p.writes, rg.aov) ? 1u : 0u, t.dispatch_ranges,
                   fp.tile_pixels / (2 * tile_width) / std::max<std::uint32_t>(t.dispatch_ranges, 1)};

      if (consumes_queue(p.kernel) && !prepared[p.bounce]) {
        // Turn this bounce's device count into dispatch arguments, empty the next queue.
        prepared[p.bounce] = true;
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, t.pipelines->get({"queue_args", t.spec_flags, fp.light_count, false}));
        vkCmdPushConstants(cmd, t.pipelines->layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, 1, 1, 1);
        const std::array<VkBufferMemoryBarrier, 2> bbs = {
            buffer_barrier(t.counters, VK_ACCESS_SHADER_WRITE_BIT, kShaderRW),
            buffer_barrier(t.dispatch, VK_ACCESS_SHADER_WRITE_BIT, VK_ACCESS_INDIRECT_COMMAND_READ_BIT)};
        vkCmdPipelineBarrier(cmd, kStages, kStages, 0, 0, nullptr, 2, bbs.data(), 0, nullptr);
      }

      bool has_output = false;
      for (BufferId w : p.writes)
        if ((w == rg.rays[0] || w == rg.rays[1]) && w != p.items_from && p.kernel == Kernel::shade) has_output = true;
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                        t.pipelines->get({kernel_name(p.kernel), t.spec_flags, fp.light_count, has_output}));
      vkCmdPushConstants(cmd, t.pipelines->layout(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
      if (p.items_from != kNoBuffer && p.bounce > 0)
        vkCmdDispatchIndirect(cmd, t.dispatch, VkDeviceSize(p.bounce) * sizeof(VkDispatchIndirectCommand));
      else
        vkCmdDispatch(cmd, groups, 1, 1);
      t.stamps->stamp(cmd, stamp++);
      out.stamp_pass.push_back(pid);
    }
  }
  // The host reads film, AOV and counters after the fence.
  VkMemoryBarrier mb{};
  mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
  mb.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, kStages, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0, nullptr);
  return out;
}

}  // namespace raio::vk
