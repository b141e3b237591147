#include "cpu_backend.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cpu/cpu_intersect.h"
#include "cpu/cpu_shade.h"
#include "engine/pixel_rect.h"
#include "shared/bindings.h"
#include "shared/stages.h"

namespace raio::cpu {
namespace {

using Clock = std::chrono::steady_clock;

// Batch-local instances of the graph's transient buffers, made from their declarations: a
// per-pixel buffer holds a batch's worth, a fixed one (counters) its declared size.
struct alignas(64) CacheLine {
  std::uint32_t words[16];
};
struct BatchBuffers {
  std::vector<std::vector<CacheLine>> data;  // by BufferId; empty for persistent buffers
  std::vector<std::uint8_t> occluded;            // occlude's answers, one per shadow slot
  const RenderGraph* graph = nullptr;
  void prepare(const RenderGraph& rg, std::size_t batch) {
    if (graph == &rg && !data.empty()) return;
    graph = &rg;
    const FrameGraph& g = rg.graph;
    data.assign(g.buffer_count(), {});
    std::size_t shadows = 0;
    for (BufferId b = 0; b < g.buffer_count(); ++b) {
      const BufferDecl& d = g.buffer(b);
      if (d.lifetime != Lifetime::transient) continue;
      const std::size_t elements = d.per_pixel ? d.per_pixel * batch : d.capacity;
      data[b].assign((elements * d.element_size + 63) / 64, CacheLine{});
      if (d.per_pixel) shadows = std::max(shadows, elements);  // the shadow slots are the largest queue
    }
    occluded.assign(shadows, 0);
  }
  template <class T>
  T* at(BufferId b) {
    return b == kNoBuffer ? nullptr : reinterpret_cast<T*>(data[b].data());
  }
  void zero(const FrameGraph& g) {
    for (BufferId b = 0; b < g.buffer_count(); ++b)
      if (g.buffer(b).zeroed) std::fill(data[b].begin(), data[b].end(), CacheLine{});
  }
};

// The film a pass adds to: the host film of the frame's region, indexed by film index.
struct Target {
  glm::vec4* film = nullptr;
  gpu::AovItem* aov = nullptr;
};

struct PassAccum {
  std::int64_t ns = 0;
  std::uint64_t items = 0;
};

class CpuBackend final : public Backend {
 public:
  CpuBackend(int threads, std::size_t batch_pixels)
      : threads_(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()))),
        batch_(std::max<std::size_t>(batch_pixels, 1)),
        arena_(threads_) {}

  std::string name() const override { return "cpu"; }
  std::string device() const override {
    return cpu_description() + ", " + std::to_string(threads_) + (threads_ == 1 ? " thread" : " threads");
  }
  // Nothing is allocated per tile (batches are the unit of work and of memory), so a tile may
  // be any rectangle; below one batch per thread some threads would have nothing to do.
  TileLimits tile_limits(std::uint32_t) const override {
    TileLimits t;
    t.max_pixels = std::size_t(1) << 28;
    t.min_pixels = batch_ * std::size_t(threads_);
    t.preferred_pixels = 8 * t.min_pixels;
    t.max_film_pixels = std::size_t(1) << 28;
    return t;
  }
  bool film_in_host_memory() const override { return true; }

  void load_scene(const PreparedScene& scene) override {
    scene_ = scene;
    view_ = scene_view(scene_);
    // Alpha cut-outs and single-sided triangles included: the wide kernels filter their hits as
    // the shared traversal does (cpu_accel_kernels.h).
    accel_ = build_cpu_accel(scene_);
  }

  // The CPU's memory is the host's: its film is the host film, so resolve and upload copy nothing.
  void begin_frame(const FrameSetup& setup) override {
    setup_ = setup;
    for (BatchBuffers& b : buffers_) b.graph = nullptr;  // remade from the new graph's declarations
    target_.film = setup.host->sums.data();
    target_.aov = setup.host->aov.empty() ? nullptr : setup.host->aov.data();
  }
  void resolve(std::span<const PixelRect>) override {}
  void upload(std::span<const PixelRect>) override {}
  Transfers transfers() const override { return {}; }

  void render_tiles(std::span<const PixelRect> tiles, std::uint32_t first_sample, std::uint32_t samples,
                    std::vector<PassTime>& timings, const std::function<void(std::uint64_t)>& on_work) override {
    const RenderGraph& rg = *setup_.graph;
    const FrameGraph& g = rg.graph;
    // Every batch of every tile, in one parallel loop: (tile, first tile-local pixel).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> work;
    for (std::uint32_t t = 0; t < tiles.size(); ++t)
      for (std::size_t first = 0; first < tiles[t].pixels(); first += batch_) work.emplace_back(t, std::uint32_t(first));
    tbb::enumerable_thread_specific<std::vector<PassAccum>> accums(std::vector<PassAccum>(g.pass_count()));

    const auto w0 = Clock::now();
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, work.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
        BatchBuffers& buf = buffers_.local();
        std::vector<PassAccum>& acc = accums.local();
        buf.prepare(rg, batch_);
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
          const PixelRect& tile = tiles[work[b].first];
          const std::size_t first = work[b].second;
          const std::size_t count = std::min(batch_, tile.pixels() - first);
          gpu::FrameParams fp = setup_.fp;
          set_tile(fp, setup_.host->region, tile);
          buf.zero(g);
          for (std::uint32_t s = 0; s < samples; ++s) {
            fp.sample_index = first_sample + s;
            for (PassId pid : g.order()) {
              const auto t0 = Clock::now();
              const std::uint64_t items = run_pass(rg, pid, fp, setup_.camera, target_, buf, first, count);
              acc[pid].ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
              acc[pid].items += items;
            }
          }
          if (on_work) on_work(std::uint64_t(count) * samples);
        }
      });
    });
    const double wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - w0).count();

    // Passes interleave inside every batch, so a pass has no wall time of its own: give each
    // its share of the call's wall time in proportion to the thread time it used.
    std::vector<PassAccum> total(g.pass_count());
    std::int64_t all_ns = 0;
    for (const auto& a : accums)
      for (std::size_t p = 0; p < a.size(); ++p) {
        total[p].ns += a[p].ns;
        total[p].items += a[p].items;
        all_ns += a[p].ns;
      }
    for (PassId pid : g.order()) {
      PassTime pt;
      pt.pass = g.pass(pid).name;
      pt.stage = g.pass(pid).stage;
      pt.ms = all_ns > 0 ? wall_ms * double(total[pid].ns) / double(all_ns) : 0.0;
      pt.items = total[pid].items;
      pt.bytes = total[pid].items * g.bytes_per_item(pid);
      timings.push_back(std::move(pt));
    }
  }

 private:
  // The pass's buffer at a binding (kernels/shared/bindings.h), as the graph declares it.
  static BufferId at(const FrameGraph& g, PassId pid, std::uint32_t binding) {
    const Use* u = g.use_at(pid, binding);
    return u ? u->buffer : kNoBuffer;
  }
  // Live items of the queue a pass consumes: the batch's pixels for camera rays, else the
  // count the previous bounce's shade appended (set by queue_args), as on the device.
  static std::size_t queue_count(const PassDecl& p, const std::uint32_t* counters, std::size_t count) {
    return (p.bounce == 0 || !counters) ? count : counters[gpu::RAIO_COUNTER_QUEUE + p.bounce];
  }

  std::uint64_t run_pass(const RenderGraph& rg, PassId pid, const gpu::FrameParams& fp, const gpu::Camera& cam,
                         Target target, BatchBuffers& buf, std::size_t first, std::size_t count) const {
    const FrameGraph& g = rg.graph;
    const PassDecl& p = g.pass(pid);
    const gpu::SceneView& scene = view_;
    glm::vec4* film = target.film;  // indexed by RayItem.pixel, the film index
    std::uint32_t* counters = buf.at<std::uint32_t>(at(g, pid, gpu::RAIO_BIND_COUNTERS));
    gpu::RayItem* rays = buf.at<gpu::RayItem>(at(g, pid, gpu::RAIO_BIND_RAYS_IN));
    const std::size_t n = queue_count(p, counters, count);
    switch (p.kernel) {
      case Kernel::fill_x:
      case Kernel::fill_y: {
        const bool by_x = p.kernel == Kernel::fill_x;
        for (std::size_t i = first; i < first + count; ++i) {
          const gpu::uvec3 px = gpu::tile_pixel(fp, std::uint32_t(i));
          film[px.z] += glm::vec4(gpu::fill_color(fp, px.x, px.y, by_x), 0.0f);
        }
        return count;
      }
      case Kernel::raygen: {
        raygen_batch(fp, cam, std::uint32_t(first), count, rays);
        return count;
      }
      case Kernel::queue_args: {
        // The device's bookkeeping kernel (kernels/queue_args.comp) over the batch's counters;
        // the dispatch arguments it also writes mean nothing to a loop.
        const std::uint32_t b = p.bounce;
        counters[gpu::RAIO_COUNTER_QUEUE + b] = std::uint32_t(n);
        counters[gpu::RAIO_COUNTER_RAY_TOTAL + b] += std::uint32_t(n);
        if (b + 1 < gpu::RAIO_MAX_TRACKED_BOUNCES) counters[gpu::RAIO_COUNTER_QUEUE + b + 1] = 0;
        return count;
      }
      case Kernel::shade_direction: {
        for (std::size_t i = 0; i < n; ++i) film[rays[i].pixel] += glm::vec4(gpu::direction_color(rays[i]), 0.0f);
        return n;
      }
      case Kernel::intersect: {
        intersect_batch(accel_, scene, fp, rays, buf.at<gpu::HitItem>(at(g, pid, gpu::RAIO_BIND_HITS)), n);
        return n;
      }
      case Kernel::shade:
        return shade(g, pid, fp, cam, target, buf, rays, n, counters);
      case Kernel::occlude: {
        const gpu::ShadowItem* shadows = buf.at<gpu::ShadowItem>(at(g, pid, gpu::RAIO_BIND_SHADOWS));
        const std::size_t slots = n * fp.light_count;
        const std::size_t tested = occluded_batch(accel_, scene, fp, shadows, buf.occluded.data(), slots);
        // Lights in index order per ray: the same order of additions as the Vulkan kernel.
        for (std::size_t k = 0; k < slots; ++k) {
          const gpu::ShadowItem& sh = shadows[k];
          if (sh.tmax > 0.0f && !buf.occluded[k]) film[sh.pixel] += glm::vec4(sh.radiance, 0.0f);
        }
        if (counters) counters[gpu::RAIO_COUNTER_SHADOW_TOTAL + p.bounce] += std::uint32_t(tested);
        return tested;
      }
    }
    return 0;
  }

  std::uint64_t shade(const FrameGraph& g, PassId pid, const gpu::FrameParams& fp, const gpu::Camera& cam, Target target,
                      BatchBuffers& buf, const gpu::RayItem* rays, std::size_t n, std::uint32_t* counters) const {
    const gpu::SceneView& scene = view_;
    const PassDecl& p = g.pass(pid);
    const gpu::HitItem* hits = buf.at<gpu::HitItem>(at(g, pid, gpu::RAIO_BIND_HITS));
    gpu::ShadowItem* shadows = buf.at<gpu::ShadowItem>(at(g, pid, gpu::RAIO_BIND_SHADOWS));
    gpu::RayItem* out = buf.at<gpu::RayItem>(at(g, pid, gpu::RAIO_BIND_RAYS_OUT));
    const Use* aov_use = g.use_at(pid, gpu::RAIO_BIND_AOV);
    const bool aov = target.aov && aov_use && writes(aov_use->access) && (fp.flags & gpu::RAIO_FLAG_WRITE_AOV);
    ShadeTargets st;
    st.film = target.film;
    st.aov = aov ? target.aov : nullptr;
    st.shadows = shadows;
    st.next = out;
    st.camera = &cam;
    // 16 or 8 items at a time (cpu_shade.h); one at a time where materials vary per hit.
    const std::size_t next = shade_batch(scene, fp, rays, hits, n, st);
    // The append: the next bounce's queue count, as the device's atomic counter leaves it.
    if (out && counters) counters[gpu::RAIO_COUNTER_QUEUE + p.bounce + 1] = std::uint32_t(next);
    return n;
  }

  int threads_;
  std::size_t batch_;
  tbb::task_arena arena_;
  // std::allocator: TBB's default puts the elements in tbbmalloc pools LeakSanitizer does not scan,
  // so their vectors looked leaked (fuzzing, per-input leak check).
  tbb::enumerable_thread_specific<BatchBuffers, std::allocator<BatchBuffers>> buffers_;  // kept: a batch's queues are ~250 KiB
  FrameSetup setup_;
  Target target_;
  PreparedScene scene_;
  gpu::SceneView view_{};
  CpuAccel accel_;
};

}  // namespace

std::unique_ptr<Backend> make_cpu_backend(int threads, std::size_t batch_pixels) {
  return std::make_unique<CpuBackend>(threads, batch_pixels);
}

std::string cpu_description() {
  std::string s = "x86-64";
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f"))
    s += ", AVX-512";
  else if (__builtin_cpu_supports("avx2"))
    s += ", AVX2";
  else if (__builtin_cpu_supports("sse4.2"))
    s += ", SSE4.2";
#endif
  s += ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
  return s;
}

}  // namespace raio::cpu
