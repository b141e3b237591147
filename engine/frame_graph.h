// The frame as data: every pass declares how it uses each buffer (read, write, read-write in
// place, atomic append, indirect dispatch arguments) and at which kernel binding; compile()
// orders the passes, gives each transient buffer its size, first and last use, and derives the
// barriers every executor (CPU batches, Vulkan dispatches) honours. Executors find a pass's
// buffers through its uses, by binding (kernels/shared/bindings.h), never through fixed fields.
// One graph, two executors; the graph is one sample, which executors repeat.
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
enum class Kernel { fill_x, fill_y, raygen, shade_direction, queue_args, intersect, shade, occlude };
const char* kernel_name(Kernel k);

enum class Lifetime {
  persistent,  // scene data and the film: owned by the device outside the graph, live across frames
  transient,   // queues and bookkeeping: made by the executor from the declaration, per tile
};

struct BufferDecl {
  std::string name;
  std::size_t element_size = 0;
  std::size_t capacity = 0;  // elements
  Lifetime lifetime = Lifetime::transient;
  bool zeroed = false;  // transient that starts every tile at zero (counters): readable before written
  // Transient: elements per tile pixel (capacity = per_pixel x the graph's tile pixels), so an
  // executor running part of a tile at a time (the CPU's batches) sizes it for that part; 0:
  // a fixed number of elements.
  std::size_t per_pixel = 0;
};

enum class Access {
  read,        // loads
  write,       // stores, no loads
  read_write,  // loads and stores of the same records (the film)
  append,      // atomic read-modify-write (queue counters, tallies)
  indirect,    // dispatch arguments of the pass itself
};
const char* access_name(Access a);
bool reads(Access a);
bool writes(Access a);

struct Use {
  BufferId buffer = kNoBuffer;
  Access access = Access::read;
  std::uint32_t binding = 0;  // the kernel's binding (kernels/shared/bindings.h)
};

enum class Dispatch {
  tile_pixels,  // one invocation per pixel of the tile
  single,       // one invocation (bookkeeping)
  indirect,     // arguments from the pass's Access::indirect buffer, record `bounce`
};

struct PassDecl {
  std::string name;   // unique within the graph, e.g. "intersect.1"
  std::string stage;  // statistics key: fill, raygen, intersect, shade, occlude; "" for bookkeeping
  Kernel kernel = Kernel::raygen;
  std::vector<Use> uses;
  Dispatch dispatch = Dispatch::tile_pixels;
  std::uint32_t bounce = 0;
  // Word of the buffer at the counters binding that counts the pass's items over the tile's
  // samples; -1: one item per tile pixel and sample.
  std::int32_t items_word = -1;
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

  // Validates names, ids and bindings, orders passes (declaration order, which must respect
  // every read-after-write), finds buffer lifetimes and the barriers before each pass. Passes
  // whose writes are never read and that write no persistent buffer are culled.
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
  // Bytes a pass moves per item in transient buffers and writes, from element sizes.
  std::size_t bytes_per_item(PassId p) const;

  // The pass's use at `binding`, or null.
  const Use* use_at(PassId p, std::uint32_t binding) const;
  // The buffer some live pass uses at `binding` (the first in order), or kNoBuffer.
  BufferId buffer_at(std::uint32_t binding) const;
  // How the live passes use b, or-ed: what the executor must make it able to do.
  bool read_by_any(BufferId b) const;
  bool used_as_indirect(BufferId b) const;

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
