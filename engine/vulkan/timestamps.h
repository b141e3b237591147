// Timestamp queries for per-pass timing: ticks masked to timestampValidBits (so a wrap between
// two stamps still gives the right delta) and scaled by timestampPeriod.
#pragma once
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

namespace raio::vk {

class Context;

class TimestampPool {
 public:
  explicit TimestampPool(const Context& ctx);
  ~TimestampPool();
  TimestampPool(const TimestampPool&) = delete;
  TimestampPool& operator=(const TimestampPool&) = delete;

  // Grows the pool to hold `count` stamps; only between submits.
  void reserve(std::uint32_t count);
  void reset(VkCommandBuffer cmd, std::uint32_t count) const;
  // Stamps when every earlier command has finished (bottom of pipe), so consecutive stamps
  // bracket exactly the work recorded between them.
  void stamp(VkCommandBuffer cmd, std::uint32_t index) const;
  // Waits for the results; returns `count` raw ticks.
  std::vector<std::uint64_t> read(std::uint32_t count) const;
  double delta_ms(std::uint64_t begin, std::uint64_t end) const;

 private:
  VkDevice device_;
  VkQueryPool pool_ = VK_NULL_HANDLE;
  std::uint32_t capacity_ = 0;
  std::uint64_t mask_ = 0;
  double period_ns_ = 1.0;
};

}  // namespace raio::vk
