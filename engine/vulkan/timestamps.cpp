#include "timestamps.h"

#include "context.h"
#include "engine/error.h"
#include "vk_check.h"

namespace raio::vk {

TimestampPool::TimestampPool(const Context& ctx) : device_(ctx.device()) {
  const std::uint32_t bits = ctx.info().timestamp_valid_bits;
  if (bits == 0) throw Error("vulkan", ctx.info().name + ": the compute queue has no timestamps (timestampValidBits = 0)");
  mask_ = bits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << bits) - 1;
  period_ns_ = ctx.limits().timestampPeriod;
}

TimestampPool::~TimestampPool() {
  if (pool_) vkDestroyQueryPool(device_, pool_, nullptr);
}

void TimestampPool::reserve(std::uint32_t count) {
  if (count <= capacity_) return;
  if (pool_) vkDestroyQueryPool(device_, pool_, nullptr);
  pool_ = VK_NULL_HANDLE;
  VkQueryPoolCreateInfo ci{};
  ci.sType = VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO;
  ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
  ci.queryCount = count;
  RAIO_VK_CHECK(vkCreateQueryPool(device_, &ci, nullptr, &pool_));
  capacity_ = count;
}

void TimestampPool::reset(VkCommandBuffer cmd, std::uint32_t count) const { vkCmdResetQueryPool(cmd, pool_, 0, count); }

void TimestampPool::stamp(VkCommandBuffer cmd, std::uint32_t index) const {
  vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool_, index);
}

std::vector<std::uint64_t> TimestampPool::read(std::uint32_t count) const {
  std::vector<std::uint64_t> ticks(count);
  if (count == 0) return ticks;
  RAIO_VK_CHECK(vkGetQueryPoolResults(device_, pool_, 0, count, count * sizeof(std::uint64_t), ticks.data(),
                                      sizeof(std::uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return ticks;
}

double TimestampPool::delta_ms(std::uint64_t begin, std::uint64_t end) const {
  return double((end - begin) & mask_) * period_ns_ * 1e-6;
}

}  // namespace raio::vk
