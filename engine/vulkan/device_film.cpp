#include "device_film.h"

#include <cstring>
#include <vector>

#include "barriers.h"
#include "command_slot.h"
#include "context.h"

namespace raio::vk {
namespace {

constexpr VkBufferUsageFlags kFilmUsage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

// Runs of consecutive film entries (first index, count) that make up the tiles.
struct Run {
  std::size_t first = 0, count = 0;
};
std::vector<Run> runs_of(std::span<const PixelRect> tiles, const HostFilm& host) {
  std::vector<Run> out;
  for (const PixelRect& t : tiles) {
    if (t.w == host.region.w) {
      out.push_back({host.index(t.x, t.y), t.pixels()});
      continue;
    }
    for (std::uint32_t y = t.y; y < t.y + t.h; ++y) out.push_back({host.index(t.x, y), t.w});
  }
  return out;
}

// Copies the runs of `elem`-byte records between a device buffer and host memory. Mapped
// memory (lavapipe, integrated GPUs, resizable BAR) is copied directly: every submit before
// this one was waited for and ends with a barrier to host reads. Otherwise through a staging
// buffer and one copy command per run.
std::uint64_t copy_runs(const Context& ctx, CommandSlot& slot, const Buffer& buffer, std::size_t elem,
                        const std::vector<Run>& runs, void* host, bool to_host) {
  std::uint64_t bytes = 0;
  for (const Run& r : runs) bytes += r.count * elem;
  if (bytes == 0) return 0;
  auto* h = static_cast<std::uint8_t*>(host);
  if (buffer.mapped()) {
    auto* d = static_cast<std::uint8_t*>(buffer.mapped());
    for (const Run& r : runs) {
      if (to_host)
        std::memcpy(h + r.first * elem, d + r.first * elem, r.count * elem);
      else
        std::memcpy(d + r.first * elem, h + r.first * elem, r.count * elem);
    }
    return bytes;
  }
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, Placement::host);
  auto* s = static_cast<std::uint8_t*>(staging.mapped());
  std::vector<VkBufferCopy> copies;
  std::size_t at = 0;
  for (const Run& r : runs) {
    const VkDeviceSize dev = r.first * elem, len = r.count * elem;
    copies.push_back(to_host ? VkBufferCopy{dev, at, len} : VkBufferCopy{at, dev, len});
    if (!to_host) std::memcpy(s + at, h + r.first * elem, len);
    at += len;
  }
  slot.run(ctx, [&](VkCommandBuffer cmd) {
    constexpr VkPipelineStageFlags kCompute = VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT;
    VkMemoryBarrier before{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_SHADER_WRITE_BIT,
                           VkAccessFlags(to_host ? VK_ACCESS_TRANSFER_READ_BIT : VK_ACCESS_TRANSFER_WRITE_BIT)};
    vkCmdPipelineBarrier(cmd, kCompute, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &before, 0, nullptr, 0, nullptr);
    if (to_host)
      vkCmdCopyBuffer(cmd, buffer.get(), staging.get(), std::uint32_t(copies.size()), copies.data());
    else
      vkCmdCopyBuffer(cmd, staging.get(), buffer.get(), std::uint32_t(copies.size()), copies.data());
    VkMemoryBarrier after{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT,
                          VkAccessFlags(to_host ? VK_ACCESS_HOST_READ_BIT
                                                : VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT)};
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, to_host ? VkPipelineStageFlags(VK_PIPELINE_STAGE_HOST_BIT) : kCompute, 0, 1,
                         &after, 0, nullptr, 0, nullptr);
  });
  if (to_host) {
    at = 0;
    for (const Run& r : runs) {
      std::memcpy(h + r.first * elem, s + at, r.count * elem);
      at += r.count * elem;
    }
  }
  return bytes;
}

}  // namespace

bool DeviceFilm::ensure(const Context& ctx, std::size_t pixels, bool aov) {
  if (pixels <= pixels_ && (has_aov_ || !aov)) return false;
  { DeviceFilm old = std::move(*this); }  // the view goes before its buffer
  const std::size_t n = std::max<std::size_t>(pixels, 1);
  film_ = Buffer(ctx, n * sizeof(glm::vec4), kFilmUsage, Placement::device);
  aov_ = Buffer(ctx, (aov ? n : 1) * sizeof(gpu::AovItem), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, Placement::device);
  film_texels_ = TexelView(ctx, film_);
  pixels_ = n;
  has_aov_ = aov;
  return true;
}

void DeviceFilm::clear(VkCommandBuffer cmd) const {
  vkCmdFillBuffer(cmd, film_.get(), 0, VK_WHOLE_SIZE, 0);
  vkCmdFillBuffer(cmd, aov_.get(), 0, VK_WHOLE_SIZE, 0);
  VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_WRITE_BIT,
                     VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT};
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                       nullptr);
}

std::uint64_t DeviceFilm::to_host(const Context& ctx, CommandSlot& slot, std::span<const PixelRect> tiles,
                                  HostFilm& host, bool aov) const {
  const std::vector<Run> runs = runs_of(tiles, host);
  std::uint64_t bytes = copy_runs(ctx, slot, film_, sizeof(glm::vec4), runs, host.sums.data(), true);
  if (aov && has_aov_ && !host.aov.empty())
    bytes += copy_runs(ctx, slot, aov_, sizeof(gpu::AovItem), runs, host.aov.data(), true);
  return bytes;
}

std::uint64_t DeviceFilm::to_device(const Context& ctx, CommandSlot& slot, std::span<const PixelRect> tiles,
                                    const HostFilm& host) const {
  // The AOVs are sums over samples too: a tile moving here mid-frame brings them along.
  const std::vector<Run> runs = runs_of(tiles, host);
  std::uint64_t bytes = copy_runs(ctx, slot, film_, sizeof(glm::vec4), runs, const_cast<glm::vec4*>(host.sums.data()), false);
  if (has_aov_ && !host.aov.empty())
    bytes += copy_runs(ctx, slot, aov_, sizeof(gpu::AovItem), runs, const_cast<gpu::AovItem*>(host.aov.data()), false);
  return bytes;
}

}  // namespace raio::vk
