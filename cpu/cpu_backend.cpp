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
#include "shared/stages.h"

namespace raio::cpu {
namespace {

using Clock = std::chrono::steady_clock;

// Batch-local instances of the graph's transient buffers.
struct BatchBuffers {
  std::vector<gpu::RayItem> rays[2];
  std::size_t count[2] = {0, 0};
  std::vector<gpu::HitItem> hits;
  std::vector<gpu::ShadowItem> shadows;
  std::vector<std::uint8_t> occluded;
  void reserve(std::size_t n, std::size_t lights) {
    for (auto& r : rays) r.resize(n);
    hits.resize(n);
    shadows.resize(n * std::max<std::size_t>(lights, 1));
    occluded.resize(shadows.size());
  }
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
  std::size_t max_tile_pixels(std::uint32_t) const override { return std::size_t(1) << 22; }

  void load_scene(const PreparedScene& scene) override {
    scene_ = scene;
    view_.triangles = scene_.triangles.data();
    view_.nodes = scene_.nodes.empty() ? nullptr : scene_.nodes.data();
    view_.normals = scene_.normals.empty() ? nullptr : scene_.normals.data();
    view_.materials = scene_.materials.data();
    view_.lights = scene_.lights.empty() ? nullptr : scene_.lights.data();
    auto or_null = [](const auto& v) { return v.empty() ? nullptr : v.data(); };
    view_.texel_pool = or_null(scene_.textures.words);
    view_.texture_refs = or_null(scene_.textures.refs);
    view_.shading_materials = or_null(scene_.shading_materials);
    view_.uvs = or_null(scene_.uvs);
    view_.colors = or_null(scene_.colors);
    view_.tangents = or_null(scene_.tangents);
    view_.sky = scene_.sky;
    // The wide SIMD traversal (cpu_accel) has no alpha test or back-face filter: scenes with
    // either run the shared traversal, exactly what the Vulkan kernels run.
    accel_ = scene_.hit_filter ? CpuAccel{} : build_cpu_accel(scene_);
  }

  void render_tile(const RenderGraph& rg, const gpu::FrameParams& fp, std::uint32_t samples,
                   const gpu::Camera& camera, TileTarget target, std::vector<PassTime>& timings) override {
    const FrameGraph& g = rg.graph;
    const std::size_t n = fp.tile_pixels;
    const std::size_t batches = (n + batch_ - 1) / batch_;
    const std::size_t lights = fp.light_count;
    tbb::enumerable_thread_specific<BatchBuffers> buffers;
    tbb::enumerable_thread_specific<std::vector<PassAccum>> accums(std::vector<PassAccum>(g.pass_count()));

    const auto w0 = Clock::now();
    arena_.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, batches, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        BatchBuffers& buf = buffers.local();
        std::vector<PassAccum>& acc = accums.local();
        if (buf.hits.size() < batch_ || buf.shadows.size() < batch_ * std::max<std::size_t>(lights, 1))
          buf.reserve(batch_, lights);
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
          const std::size_t first = b * batch_;
          const std::size_t count = std::min(batch_, n - first);
          for (std::uint32_t s = 0; s < samples; ++s) {
            gpu::FrameParams sfp = fp;
            sfp.sample_index = fp.sample_index + s;
            for (PassId pid : g.order()) {
              const auto t0 = Clock::now();
              const std::uint64_t items = run_pass(rg, pid, sfp, camera, target, buf, first, count);
              acc[pid].ns += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
              acc[pid].items += items;
            }
          }
        }
      });
    });
    const double wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - w0).count();

    // Passes interleave inside every batch, so a pass has no wall time of its own: give each
    // its share of the tile's wall time in proportion to the thread time it used.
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
  // Index of the batch-local ray queue holding graph buffer b.
  static int queue_of(const RenderGraph& rg, BufferId b) { return b == rg.rays[1] ? 1 : 0; }

  std::uint64_t run_pass(const RenderGraph& rg, PassId pid, const gpu::FrameParams& fp, const gpu::Camera& cam,
                         TileTarget target, BatchBuffers& buf, std::size_t first, std::size_t count) const {
    const PassDecl& p = rg.graph.pass(pid);
    const gpu::SceneView& scene = view_;
    glm::vec4* film = target.film;
    auto local = [&](std::uint32_t pixel) { return std::size_t(pixel - fp.tile_offset); };
    switch (p.kernel) {
      case Kernel::fill_x:
      case Kernel::fill_y: {
        const bool by_x = p.kernel == Kernel::fill_x;
        for (std::size_t i = first; i < first + count; ++i)
          film[i] += glm::vec4(gpu::fill_color(fp, std::uint32_t(i), by_x), 0.0f);
        return count;
      }
      case Kernel::raygen: {
        const int q = queue_of(rg, p.writes[0]);
        raygen_batch(fp, cam, std::uint32_t(first), count, buf.rays[q].data());
        buf.count[q] = count;
        return count;
      }
      case Kernel::shade_direction: {
        const int q = queue_of(rg, p.items_from);
        for (std::size_t i = 0; i < buf.count[q]; ++i) {
          const gpu::RayItem& r = buf.rays[q][i];
          film[local(r.pixel)] += glm::vec4(gpu::direction_color(r), 0.0f);
        }
        return buf.count[q];
      }
      case Kernel::intersect: {
        const int q = queue_of(rg, p.items_from);
        intersect_batch(accel_, scene, fp, buf.rays[q].data(), buf.hits.data(), buf.count[q]);
        return buf.count[q];
      }
      case Kernel::shade: return shade(rg, p, fp, cam, target, buf);
      case Kernel::occlude: {
        const int q = queue_of(rg, p.items_from);
        const std::size_t slots = buf.count[q] * fp.light_count;
        const std::size_t tested = occluded_batch(accel_, scene, fp, buf.shadows.data(), buf.occluded.data(), slots);
        // Lights in index order per ray: the same order of additions as the Vulkan kernel.
        for (std::size_t k = 0; k < slots; ++k) {
          const gpu::ShadowItem& sh = buf.shadows[k];
          if (sh.tmax > 0.0f && !buf.occluded[k]) film[local(sh.pixel)] += glm::vec4(sh.radiance, 0.0f);
        }
        return tested;
      }
    }
    return 0;
  }

  std::uint64_t shade(const RenderGraph& rg, const PassDecl& p, const gpu::FrameParams& fp, const gpu::Camera& cam,
                      TileTarget target, BatchBuffers& buf) const {
    const gpu::SceneView& scene = view_;
    const int q = queue_of(rg, p.items_from);
    int out = -1;
    for (BufferId w : p.writes)
      if (w == rg.rays[0] || w == rg.rays[1]) out = queue_of(rg, w);
    const bool aov = target.aov && fp.sample_index == 0 && (fp.flags & gpu::RAIO_FLAG_WRITE_AOV) &&
                     std::find(p.writes.begin(), p.writes.end(), rg.aov) != p.writes.end();
    const std::size_t n = buf.count[q];
    ShadeTargets st;
    st.film = target.film;
    st.aov = aov ? target.aov : nullptr;
    st.shadows = buf.shadows.data();
    st.next = out >= 0 ? buf.rays[out].data() : nullptr;
    st.camera = &cam;
    const std::size_t next = shade_batch(scene, fp, buf.rays[q].data(), buf.hits.data(), n, st);
    if (out >= 0) buf.count[out] = next;
    return n;
  }

  int threads_;
  std::size_t batch_;
  tbb::task_arena arena_;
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
