// The frame as data: passes declare the buffers they read and write; compile() orders them,
// gives each transient buffer its first and last use, and derives the barriers every executor
// (CPU batches, Vulkan dispatches) honours. One graph, two executors.
#pragma once
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace raio {

using BufferId = std::uint32_t;
using PassId = std::uint32_t;
inline constexpr BufferId kNoBuffer = std::numeric_limits<BufferId>::max();

// What a pass runs. The CPU executor maps each to a loop over kernels/shared/stages.h, the
// Vulkan executor to a compute pipeline of the same name (kernels/<name>.comp).
enum class Kernel { fill_x, fill_y, raygen, shade_direction, intersect, shade, occlude };
const char* kernel_name(Kernel k);

enum class Lifetime {
  persistent,  // scene data and outputs: owned outside the frame, live across frames
  transient,   // wavefront queues: created for the frame, alive from first to last use
};

struct BufferDecl {
  std::string name;
  std::size_t element_size = 0;
  std::size_t capacity = 0;  // elements per tile (transient) or in total (persistent)
  Lifetime lifetime = Lifetime::transient;
  bool counted = false;  // a queue: its live item count is kept beside it (device counter)
};

struct PassDecl {
  std::string name;   // unique within the graph, e.g. "intersect.1"
  std::string stage;  // statistics key: fill, raygen, intersect, shade, occlude
  Kernel kernel = Kernel::raygen;
  std::vector<BufferId> reads;   // binding order is the kernel's contract
  std::vector<BufferId> writes;  // a buffer both read and written appears in both
  // Queue whose count is the pass's item count (kNoBuffer: one item per tile pixel).
  BufferId items_from = kNoBuffer;
  std::uint32_t bounce = 0;
};

struct Barrier {
  enum class Hazard { read_after_write, write_after_read, write_after_write };
  BufferId buffer = kNoBuffer;
  PassId producer = 0;  // the earlier pass
  Hazard hazard = Hazard::read_after_write;
};

class FrameGraph {
 public:
  BufferId add_buffer(BufferDecl decl);
  PassId add_pass(PassDecl decl);

  // Validates names and ids, orders passes (declaration order, which must respect every
  // read-after-write), finds buffer lifetimes and the barriers before each pass. Passes whose
  // writes are never read and that write no persistent buffer are culled.
  void compile();

  const std::vector<PassId>& order() const { return order_; }
  const std::vector<Barrier>& barriers_before(PassId p) const { return barriers_[p]; }
  const BufferDecl& buffer(BufferId b) const { return buffers_[b]; }
  const PassDecl& pass(PassId p) const { return passes_[p]; }
  std::size_t buffer_count() const { return buffers_.size(); }
  std::size_t pass_count() const { return passes_.size(); }
  BufferId find_buffer(const std::string& name) const;  // kNoBuffer if absent
  bool culled(PassId p) const { return culled_[p]; }
  // First and last position in order() that touches b; {0, 0} for an unused buffer.
  std::pair<std::size_t, std::size_t> lifetime(BufferId b) const { return lifetimes_[b]; }
  // Bytes a pass moves per item, from its buffers' element sizes.
  std::size_t bytes_per_item(PassId p) const;

  std::string to_text() const;
  std::string to_graphviz() const;

 private:
  std::vector<BufferDecl> buffers_;
  std::vector<PassDecl> passes_;
  std::vector<PassId> order_;
  std::vector<bool> culled_;
  std::vector<std::vector<Barrier>> barriers_;
  std::vector<std::pair<std::size_t, std::size_t>> lifetimes_;
  bool compiled_ = false;
};

}  // namespace raio
