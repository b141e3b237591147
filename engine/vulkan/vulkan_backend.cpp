#include "vulkan_backend.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <future>
#include <limits>
#include <map>
#include <tuple>

#include "buffer.h"
#include "command_slot.h"
#include "context.h"
#include "device_film.h"
#include "device_profile.h"
#include "engine/error.h"
#include "graph_recorder.h"
#include "pipelines.h"
#include "shared/bindings.h"
#include "texel_view.h"
#include "timestamps.h"
#include "validation.h"
#include "vk_check.h"

namespace raio::vk {
namespace {

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
constexpr std::size_t kTexelBytes = 16;
// Per tile pixel, every wavefront queue: two ray queues, hits (+ shadows per light).
constexpr std::size_t kPixelBytes = 2 * sizeof(gpu::RayItem) + sizeof(gpu::HitItem);
// Per region pixel: the film and its AOVs.
constexpr std::size_t kFilmPixelBytes = sizeof(glm::vec4) + sizeof(gpu::AovItem);
// Samples per submit: bounds the timestamp pool and keeps 32-bit device totals from wrapping.
constexpr std::uint32_t kMaxSamplesPerSubmit = 64;

struct SceneBuffers {
  Buffer triangles, nodes, normals, materials, lights;
  TexelView triangle_texels, node_texels, material_texels;
  // Shading inputs (shared/bindings.h RAIO_BIND_TEXEL_POOL..TANGENTS); empty when absent.
  Buffer pool, shading_materials, texture_refs, uvs, colors, tangents;
  TexelView pool_words, shading_material_texels, texture_ref_texels, uv_texels, color_texels, tangent_texels;
  std::uint32_t triangle_count = 0, node_count = 0, light_count = 0;
  bool has_normals = false;
};

// The lights' uniform block: RAIO_MAX_LIGHTS lights, then what misses see (bindings.glsl).
struct LightBlock {
  gpu::Light lights[gpu::RAIO_MAX_LIGHTS];
  gpu::SkyParams sky;
};

// A transient buffer of the graph, made from its declaration.
struct Transient {
  Buffer buffer;
  TexelView view;
  std::size_t bytes = 0;
  VkBufferUsageFlags usage = 0;
  Placement placement = Placement::device;
};

// What one binding of a descriptor set points at.
struct Bound {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize range = 0;
  VkBufferView view = VK_NULL_HANDLE;
  bool operator<(const Bound& o) const {
    return std::tie(buffer, range, view) < std::tie(o.buffer, o.range, o.view);
  }
};
using SetContents = std::vector<Bound>;  // by binding

class VulkanBackend final : public Backend {
 public:
  explicit VulkanBackend(const VulkanOptions& o)
      : ctx_(o.context ? o.context : std::make_shared<Context>(o.device, o.validation)),
        profile_(profile_for(ctx_->info(), o.profile)),
        pipelines_(*ctx_, profile_),
        stamps_(*ctx_),
        slot_(*ctx_, false) {
    // Stand-ins for absent buffers. The validation layer counts a store a kernel holds for a
    // binding as a write even when the pass never runs it (shade.1's AOV store), so the
    // stand-in of the writable bindings is never the one a read-only binding or texel view
    // reads (a read-after-write hazard between passes otherwise).
    dummy_ = Buffer(*ctx_, 256, kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, Placement::device);
    dummy_read_ = Buffer(*ctx_, 256, kStorage | kTexels, Placement::device);
    dummy_texels_ = TexelView(*ctx_, dummy_read_);
    dummy_words_ = TexelView(*ctx_, dummy_read_, VK_FORMAT_R32_UINT, 4);
    camera_ = Buffer(*ctx_, sizeof(gpu::Camera), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, Placement::host);
  }

  ~VulkanBackend() override {
    try {
      wait_ready();
    } catch (...) {  // a failed compile is reported by render_tiles, not by the destructor
    }
    vkDeviceWaitIdle(ctx_->device());
    if (dpool_) vkDestroyDescriptorPool(ctx_->device(), dpool_, nullptr);
  }

  std::string name() const override { return "vulkan"; }
  std::string id() const override { return "vulkan:" + std::to_string(ctx_->info().index); }
  std::string device() const override {
    const DeviceInfo& d = ctx_->info();
    return d.name + " (" + d.type + ", " + d.driver + ", Vulkan " + d.api_version + ")";
  }

  TileLimits tile_limits(std::uint32_t light_count) const override {
    TileLimits t;
    t.max_pixels = max_tile_pixels(light_count);
    t.preferred_pixels = std::min(t.max_pixels, profile_.preferred_tile_pixels);
    t.min_pixels = std::min(t.max_pixels, profile_.min_tile_pixels);
    const std::size_t range = ctx_->limits().maxStorageBufferRange;
    std::size_t film = range / sizeof(gpu::AovItem);  // AOVs are the largest per-pixel record
    film = std::min<std::size_t>(film, ctx_->limits().maxTexelBufferElements);  // the film's texel view
    if (ctx_->info().device_local_bytes > 0)
      film = std::min<std::size_t>(film, ctx_->info().device_local_bytes / 4 / kFilmPixelBytes);
    t.max_film_pixels = film;
    return t;
  }

  void load_scene(const PreparedScene& s) override {
    vkDeviceWaitIdle(ctx_->device());
    { SceneBuffers old = std::move(scene_); }  // views go before their buffers
    scene_ = SceneBuffers{};
    // kernels/lane_traverse.glsl packs a node reference as child_or_first << 8 | count.
    for (const gpu::BvhNode& nd : s.nodes)
      if (nd.count > 255 || nd.child_or_first >= (1u << 24))
        throw Error("vulkan", "BVH node with " + std::to_string(nd.count) + " triangles at index " +
                                  std::to_string(nd.child_or_first) + " exceeds the traversal's 8/24-bit packing");
    // Records read by the kernels: a storage buffer with a texel view, read by the profile's path.
    const VkBufferUsageFlags read = kStorage | kTexels;
    scene_.triangles = make_scene_buffer("triangles", s.triangles.data(), s.triangles.size() * sizeof(gpu::Triangle), read);
    scene_.nodes = make_scene_buffer("bvh nodes", s.nodes.data(), s.nodes.size() * sizeof(gpu::BvhNode), read);
    scene_.normals =
        make_scene_buffer("normals", s.normals.data(), s.normals.size() * sizeof(gpu::TriangleNormals), kStorage);
    scene_.materials =
        make_scene_buffer("materials", s.materials.data(), s.materials.size() * sizeof(gpu::Material), read);
    if (scene_.triangles) scene_.triangle_texels = TexelView(*ctx_, scene_.triangles);
    if (scene_.nodes) scene_.node_texels = TexelView(*ctx_, scene_.nodes);
    if (scene_.materials) scene_.material_texels = TexelView(*ctx_, scene_.materials);
    // A uniform block of RAIO_MAX_LIGHTS lights: the shader's static size, zeros past the scene's.
    LightBlock block{};
    std::copy_n(s.lights.begin(), std::min<std::size_t>(s.lights.size(), gpu::RAIO_MAX_LIGHTS), block.lights);
    block.sky = s.sky;
    scene_.lights = make_scene_buffer("lights", &block, sizeof block, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    load_shading_inputs(s);
    scene_.triangle_count = static_cast<std::uint32_t>(s.triangles.size());
    scene_.node_count = static_cast<std::uint32_t>(s.nodes.size());
    scene_.light_count = static_cast<std::uint32_t>(s.lights.size());
    scene_.has_normals = !s.normals.empty();
  }

  void begin_frame(const FrameSetup& setup) override {
    const RenderGraph& rg = *setup.graph;
    const FrameGraph& g = rg.graph;
    const std::size_t film_pixels = setup.host->region.pixels();
    const TileLimits limits = tile_limits(setup.fp.light_count);
    if (!scene_.lights) throw Error("vulkan", "begin_frame before load_scene");
    if (setup.fp.light_count > scene_.light_count || setup.fp.light_count > gpu::RAIO_MAX_LIGHTS)
      throw Error("vulkan", "frame asks for " + std::to_string(setup.fp.light_count) + " lights, the scene has " +
                                std::to_string(scene_.light_count));
    const BufferId film_id = g.buffer_at(gpu::RAIO_BIND_FILM);
    if (film_id == kNoBuffer) throw Error("vulkan", "the frame graph writes no film");
    if (film_pixels > limits.max_film_pixels || g.buffer(film_id).capacity < film_pixels)
      throw Error("vulkan", "a frame region of " + std::to_string(film_pixels) +
                                " pixels exceeds this device's film limit of " + std::to_string(limits.max_film_pixels));
    const std::size_t tile = tile_capacity(rg);
    if (tile > limits.max_pixels)
      throw Error("vulkan", "tiles of " + std::to_string(tile) + " pixels exceed the device limit of " +
                                std::to_string(limits.max_pixels));
    setup_ = setup;
    wait_ready();
    vkDeviceWaitIdle(ctx_->device());
    make_transients(g);
    film_.ensure(*ctx_, film_pixels, g.buffer_at(gpu::RAIO_BIND_AOV) != kNoBuffer);
    physical_ = physical_buffers(g);
    make_pass_sets(g);
    std::memcpy(camera_.mapped(), &setup.camera, sizeof setup.camera);
    transfers_.to_device += sizeof setup.camera;
    slot_.run(*ctx_, [&](VkCommandBuffer cmd) { film_.clear(cmd); });
    // The frame's pipelines compile (a JIT on lavapipe: tens to hundreds of ms per kernel when
    // Mesa's shader cache is cold) on a thread of their own; the scheduler gives this device
    // tiles once ready() says they are built, so the other devices never wait for them.
    const std::vector<SpecKey> keys = pipeline_keys(rg, spec_flags(rg, setup.fp), setup.fp.light_count);
    warmup_ = std::async(std::launch::async, [this, keys] {
      for (const SpecKey& k : keys) pipelines_.get(k);
    });
  }

  bool ready() const override {
    return !warmup_.valid() || warmup_.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
  }

  void render_tiles(std::span<const PixelRect> tiles, std::uint32_t first_sample, std::uint32_t samples,
                    std::vector<PassTime>& timings, const std::function<void(std::uint64_t)>& on_work) override {
    wait_ready();
    const RenderGraph& rg = *setup_.graph;
    const FrameGraph& g = rg.graph;
    const std::size_t capacity = tile_capacity(rg);
    RecordTarget rt;
    rt.cmd = slot_.cmd();
    rt.pipelines = &pipelines_;
    rt.stamps = &stamps_;
    rt.pass_sets = pass_sets_;
    rt.physical = physical_;
    rt.spec_flags = spec_flags(rg, setup_.fp);
    rt.dispatch_ranges = profile_.dispatch_ranges;

    std::vector<PassTime> sums(g.pass_count());
    for (const PixelRect& tile : tiles) {
      const std::size_t n = tile.pixels();
      if (n == 0 || samples == 0) continue;
      if (n > capacity)
        throw Error("vulkan", "tile of " + std::to_string(n) + " pixels exceeds the graph's capacity of " +
                                  std::to_string(capacity));
      gpu::FrameParams fp = setup_.fp;
      set_tile(fp, setup_.host->region, tile);
      const std::uint64_t slots = std::uint64_t(n) * std::max<std::uint32_t>(fp.light_count, 1);
      const std::uint32_t chunk = std::max<std::uint32_t>(
          1, std::min<std::uint64_t>(kMaxSamplesPerSubmit, std::numeric_limits<std::uint32_t>::max() / slots));
      for (std::uint32_t done = 0; done < samples;) {
        const std::uint32_t run = std::min(chunk, samples - done);
        fp.sample_index = first_sample + done;
        submit_chunk(rg, fp, run, rt, sums);
        done += run;
        if (on_work) on_work(std::uint64_t(n) * run);
      }
    }
    for (PassId pid : g.order()) {
      PassTime& pt = sums[pid];
      pt.pass = g.pass(pid).name;
      pt.stage = g.pass(pid).stage;
      pt.bytes = pt.items * g.bytes_per_item(pid);
      timings.push_back(pt);
    }
  }

  void resolve(std::span<const PixelRect> tiles) override {
    const bool aov = setup_.graph->graph.buffer_at(gpu::RAIO_BIND_AOV) != kNoBuffer &&
                     (setup_.fp.flags & gpu::RAIO_FLAG_WRITE_AOV);
    transfers_.to_host += film_.to_host(*ctx_, slot_, tiles, *setup_.host, aov);
  }

  void upload(std::span<const PixelRect> tiles) override {
    transfers_.to_device += film_.to_device(*ctx_, slot_, tiles, *setup_.host);
  }

  Transfers transfers() const override { return transfers_; }

 private:
  // Joins the pipeline compile of the frame begun last; rethrows its error.
  void wait_ready() {
    if (warmup_.valid()) warmup_.get();
  }

  std::size_t max_tile_pixels(std::uint32_t light_count) const {
    const std::size_t range = ctx_->limits().maxStorageBufferRange;
    const std::size_t lights = std::max<std::uint32_t>(light_count, 1);
    // The largest per-pixel buffer must fit one descriptor range.
    std::size_t n = range / std::max(sizeof(gpu::RayItem), lights * sizeof(gpu::ShadowItem));
    // And its texel view the texel limit.
    n = std::min<std::size_t>(n, std::size_t(ctx_->limits().maxTexelBufferElements) * kTexelBytes /
                                     std::max(sizeof(gpu::RayItem), lights * sizeof(gpu::ShadowItem)));
    n = std::min<std::size_t>(n, std::size_t(ctx_->limits().maxComputeWorkGroupCount[0]) * gpu::RAIO_WORKGROUP_SIZE);
    // And all of them together at most a quarter of the device-local heap (the film and the
    // scene need the rest).
    const std::size_t per_pixel = kPixelBytes + lights * sizeof(gpu::ShadowItem);
    if (ctx_->info().device_local_bytes > 0) n = std::min<std::size_t>(n, ctx_->info().device_local_bytes / 4 / per_pixel);
    // raygen's tile-local divisions run in float: exact for quotients below 2^21 (exact_div.h).
    n = std::min<std::size_t>(n, std::size_t(1) << 21);
    return n;
  }

  // The largest tile the graph's queues hold: a per-pixel transient's capacity over its
  // elements per pixel (the film is the region's, not the tile's).
  static std::size_t tile_capacity(const RenderGraph& rg) {
    const FrameGraph& g = rg.graph;
    for (BufferId b = 0; b < g.buffer_count(); ++b)
      if (g.buffer(b).lifetime == Lifetime::transient && g.buffer(b).per_pixel)
        return g.buffer(b).capacity / g.buffer(b).per_pixel;
    return rg.options.tile_pixels;
  }

  void submit_chunk(const RenderGraph& rg, const gpu::FrameParams& fp, std::uint32_t samples, const RecordTarget& rt,
                    std::vector<PassTime>& sums) {
    stamps_.reserve(stamps_needed(rg, samples));
    RAIO_VK_CHECK(vkResetCommandBuffer(slot_.cmd(), 0));
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    RAIO_VK_CHECK(vkBeginCommandBuffer(slot_.cmd(), &bi));
    const RecordedTile rec = record_graph(rt, rg, fp, samples);
    RAIO_VK_CHECK(vkEndCommandBuffer(slot_.cmd()));
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = slot_.cmd_ptr();
    ctx_->submit(si, slot_.fence());
    RAIO_VK_CHECK(
        vkWaitForFences(ctx_->device(), 1, slot_.fence_ptr(), VK_TRUE, std::numeric_limits<std::uint64_t>::max()));
    RAIO_VK_CHECK(vkResetFences(ctx_->device(), 1, slot_.fence_ptr()));

    // The one readback of the chunk: timestamps and the device's item totals.
    const std::vector<std::uint64_t> ticks = stamps_.read(rec.stamp_count);
    transfers_.to_host += rec.stamp_count * sizeof(std::uint64_t);
    for (std::size_t i = 0; i < rec.stamp_pass.size(); ++i) sums[rec.stamp_pass[i]].ms += stamps_.delta_ms(ticks[i], ticks[i + 1]);
    const FrameGraph& g = rg.graph;
    const BufferId counter_id = g.buffer_at(gpu::RAIO_BIND_COUNTERS);
    const auto* counters = counter_id == kNoBuffer ? nullptr : static_cast<const std::uint32_t*>(transients_[counter_id].buffer.mapped());
    if (counters) transfers_.to_host += g.buffer(counter_id).capacity * g.buffer(counter_id).element_size;
    for (PassId pid : g.order()) {
      const PassDecl& p = g.pass(pid);
      sums[pid].items += (p.items_word >= 0 && counters) ? std::uint64_t(counters[p.items_word])
                                                          : std::uint64_t(fp.tile_pixels) * samples;
    }
  }

  // Textures and per-triangle material inputs, as texel buffers (RAIO_FLAG_SHADING_INPUTS).
  void load_shading_inputs(const PreparedScene& s) {
    auto texels = [&](const char* what, const auto& v, Buffer& buf, TexelView& view) {
      buf = make_scene_buffer(what, v.data(), v.size() * sizeof(v[0]), kTexels);
      if (buf) view = TexelView(*ctx_, buf);
    };
    scene_.pool = make_scene_buffer("texel pool", s.textures.words.data(), s.textures.words.size() * 4, kTexels, 4);
    if (scene_.pool) scene_.pool_words = TexelView(*ctx_, scene_.pool, VK_FORMAT_R32_UINT, 4);
    texels("texture refs", s.textures.refs, scene_.texture_refs, scene_.texture_ref_texels);
    texels("shading materials", s.shading_materials, scene_.shading_materials, scene_.shading_material_texels);
    texels("uvs", s.uvs, scene_.uvs, scene_.uv_texels);
    texels("colors", s.colors, scene_.colors, scene_.color_texels);
    texels("tangents", s.tangents, scene_.tangents, scene_.tangent_texels);
  }

  Buffer make_scene_buffer(const char* what, const void* data, std::size_t bytes, VkBufferUsageFlags usage,
                           std::size_t texel_bytes = kTexelBytes) {
    if (bytes == 0) return {};
    // The binding the profile reads it through must hold it whole.
    std::size_t limit = ctx_->limits().maxUniformBufferRange;
    if (usage & kStorage) limit = ctx_->limits().maxStorageBufferRange;
    if ((usage & kTexels) && (profile_.texel_reads || !(usage & kStorage)))
      limit = std::size_t(ctx_->limits().maxTexelBufferElements) * texel_bytes;
    if (bytes > limit)
      throw Error("vulkan", std::string("scene ") + what + " take " + std::to_string(bytes) +
                                " bytes, more than this device allows for one binding (" + std::to_string(limit) + ")");
    Buffer b(*ctx_, bytes, usage, Placement::device);
    vk::upload(*ctx_, slot_.pool(), b, data, bytes);
    transfers_.to_device += bytes;
    return b;
  }

  // The graph's transient buffers from their declarations: size, and usages from how the passes
  // use them (texel views for the buffers read on a texel-reading device, indirect arguments);
  // the counters the host reads back after each submit in host memory. Kept while the shapes match.
  void make_transients(const FrameGraph& g) {
    std::vector<Transient> next(g.buffer_count());
    bool same = transients_.size() == next.size();
    for (BufferId b = 0; b < g.buffer_count(); ++b) {
      const BufferDecl& d = g.buffer(b);
      if (d.lifetime != Lifetime::transient) continue;
      Transient& t = next[b];
      t.bytes = std::max<std::size_t>(d.capacity * d.element_size, kTexelBytes);
      t.usage = kStorage;
      if (profile_.texel_reads && g.read_by_any(b)) t.usage |= kTexels;
      if (g.used_as_indirect(b)) t.usage |= VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT;
      if (b == g.buffer_at(gpu::RAIO_BIND_COUNTERS)) t.placement = Placement::host;
      if (same) {
        const Transient& o = transients_[b];
        same = o.bytes == t.bytes && o.usage == t.usage && o.placement == t.placement && bool(o.buffer);
      }
    }
    if (same) return;
    { std::vector<Transient> old = std::move(transients_); }
    for (BufferId b = 0; b < g.buffer_count(); ++b) {
      Transient& t = next[b];
      if (t.bytes == 0) continue;
      t.buffer = Buffer(*ctx_, t.bytes, t.usage, t.placement);
      if (t.usage & kTexels) t.view = TexelView(*ctx_, t.buffer);
    }
    transients_ = std::move(next);
  }

  // A persistent buffer of the graph is the device's scene or film buffer at its binding.
  std::pair<const Buffer*, const TexelView*> persistent_at(std::uint32_t binding) const {
    switch (binding) {
      case gpu::RAIO_BIND_TRIANGLES: return {&scene_.triangles, &scene_.triangle_texels};
      case gpu::RAIO_BIND_NODES: return {&scene_.nodes, &scene_.node_texels};
      case gpu::RAIO_BIND_NORMALS: return {&scene_.normals, nullptr};
      case gpu::RAIO_BIND_MATERIALS: return {&scene_.materials, &scene_.material_texels};
      case gpu::RAIO_BIND_LIGHTS: return {&scene_.lights, nullptr};
      case gpu::RAIO_BIND_FILM: return {&film_.film(), &film_.film_texels()};
      case gpu::RAIO_BIND_AOV: return {&film_.aov(), nullptr};
      case gpu::RAIO_BIND_TEXEL_POOL: return {&scene_.pool, &scene_.pool_words};
      case gpu::RAIO_BIND_SHADING_MATERIALS: return {&scene_.shading_materials, &scene_.shading_material_texels};
      case gpu::RAIO_BIND_TEXTURE_REFS: return {&scene_.texture_refs, &scene_.texture_ref_texels};
      case gpu::RAIO_BIND_UVS: return {&scene_.uvs, &scene_.uv_texels};
      case gpu::RAIO_BIND_COLORS: return {&scene_.colors, &scene_.color_texels};
      case gpu::RAIO_BIND_TANGENTS: return {&scene_.tangents, &scene_.tangent_texels};
      default: throw Error("vulkan", "no device buffer for a persistent buffer at binding " + std::to_string(binding));
    }
  }

  std::pair<const Buffer*, const TexelView*> resource(const FrameGraph& g, const Use& u) const {
    if (g.buffer(u.buffer).lifetime == Lifetime::transient) {
      const Transient& t = transients_[u.buffer];
      return {&t.buffer, &t.view};
    }
    return persistent_at(u.binding);
  }

  std::vector<VkBuffer> physical_buffers(const FrameGraph& g) const {
    std::vector<VkBuffer> v(g.buffer_count(), dummy_.get());
    for (PassId p : g.order())
      for (const Use& u : g.pass(p).uses) {
        const Buffer* b = resource(g, u).first;
        if (b && *b) v[u.buffer] = b->get();
      }
    return v;
  }

  // What each pass's descriptor set holds, from its uses: a buffer a pass writes (or reads on a
  // storage-reading device) at its storage binding, a buffer it reads on a texel-reading device
  // at the binding's texel twin; everything else a dummy, except the camera and the lights,
  // which every kernel loads. Passes with the same contents share a set.
  void make_pass_sets(const FrameGraph& g) {
    std::map<SetContents, std::size_t> distinct;
    std::vector<SetContents> contents(g.pass_count());
    std::vector<std::size_t> set_of(g.pass_count(), 0);
    for (PassId p : g.order()) {
      SetContents c(gpu::RAIO_BINDING_COUNT);
      for (std::uint32_t b = 0; b < gpu::RAIO_BINDING_COUNT; ++b) {
        const std::uint32_t kind = gpu::binding_kind(b);
        // The pool's R32_UINT view has a dummy of its own format.
        c[b] = kind == gpu::RAIO_KIND_TEXELS  ? Bound{VK_NULL_HANDLE, 0, dummy_texels_.get()}
               : kind == gpu::RAIO_KIND_WORDS ? Bound{VK_NULL_HANDLE, 0, dummy_words_.get()}
               : b <= gpu::RAIO_BIND_MATERIALS ? Bound{dummy_read_.get(), VK_WHOLE_SIZE, VK_NULL_HANDLE}
                                              : Bound{dummy_.get(), VK_WHOLE_SIZE, VK_NULL_HANDLE};
      }
      c[gpu::RAIO_BIND_CAMERA] = {camera_.get(), VK_WHOLE_SIZE, VK_NULL_HANDLE};
      c[gpu::RAIO_BIND_LIGHTS] = {scene_.lights.get(), VK_WHOLE_SIZE, VK_NULL_HANDLE};
      for (const Use& u : g.pass(p).uses) {
        const auto [buf, view] = resource(g, u);
        if (!buf || !*buf) continue;  // absent scene data (no normals): the dummy stays
        const std::uint32_t kind = gpu::binding_kind(u.binding);
        if (kind == gpu::RAIO_KIND_TEXELS || kind == gpu::RAIO_KIND_WORDS) {  // a texel-only binding
          if (!view || !view->get()) throw Error("vulkan", "binding " + std::to_string(u.binding) + " has no texel view");
          c[u.binding] = {VK_NULL_HANDLE, 0, view->get()};
          continue;
        }
        const std::uint32_t twin = gpu::texel_twin(u.binding);
        const bool texel_read = profile_.texel_reads && twin != gpu::RAIO_NO_TWIN && reads(u.access) &&
                                u.access != Access::indirect;
        if (!texel_read || writes(u.access)) {
          c[u.binding] = {buf->get(), VK_WHOLE_SIZE, VK_NULL_HANDLE};
        } else {
          // The kernel still holds the storage path of this read (ray_word and the like pick
          // the texel path by a specialization constant), and the validation layer counts its
          // loads. The writable stand-in there would be a buffer an earlier pass wrote through
          // a binding it does not use (shade's AOV or RAYS_OUT), with no barrier: a
          // read-after-write hazard on RAYS_IN or SHADOWS. The read-only stand-in is never
          // written.
          c[u.binding] = {dummy_read_.get(), VK_WHOLE_SIZE, VK_NULL_HANDLE};
        }
        if (texel_read) {
          if (!view || !view->get()) throw Error("vulkan", "binding " + std::to_string(u.binding) + " has no texel view");
          c[twin] = {VK_NULL_HANDLE, 0, view->get()};
        }
      }
      auto [it, fresh] = distinct.try_emplace(c, distinct.size());
      set_of[p] = it->second;
      if (fresh) contents[it->second] = c;
    }
    allocate_sets(distinct.size());
    for (std::size_t k = 0; k < distinct.size(); ++k) write_set(sets_[k], contents[k]);
    pass_sets_.assign(g.pass_count(), VK_NULL_HANDLE);
    for (PassId p : g.order()) pass_sets_[p] = sets_[set_of[p]];
  }

  void allocate_sets(std::size_t n) {
    if (n > pool_sets_) {
      if (dpool_) vkDestroyDescriptorPool(ctx_->device(), dpool_, nullptr);
      pool_sets_ = std::max<std::size_t>(2 * n, 8);
      VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 0},
                                       {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 0},
                                       {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 0}};
      for (std::uint32_t b = 0; b < gpu::RAIO_BINDING_COUNT; ++b)
        for (auto& sz : sizes)
          if (sz.type == descriptor_type(b)) sz.descriptorCount += std::uint32_t(pool_sets_);
      VkDescriptorPoolCreateInfo dpi{};
      dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
      dpi.maxSets = std::uint32_t(pool_sets_);
      dpi.poolSizeCount = 3;
      dpi.pPoolSizes = sizes;
      RAIO_VK_CHECK(vkCreateDescriptorPool(ctx_->device(), &dpi, nullptr, &dpool_));
    } else {
      RAIO_VK_CHECK(vkResetDescriptorPool(ctx_->device(), dpool_, 0));
    }
    sets_.assign(n, VK_NULL_HANDLE);
    if (n == 0) return;
    std::vector<VkDescriptorSetLayout> layouts(n, pipelines_.set_layout());
    VkDescriptorSetAllocateInfo dai{};
    dai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    dai.descriptorPool = dpool_;
    dai.descriptorSetCount = std::uint32_t(n);
    dai.pSetLayouts = layouts.data();
    RAIO_VK_CHECK(vkAllocateDescriptorSets(ctx_->device(), &dai, sets_.data()));
  }

  void write_set(VkDescriptorSet set, const SetContents& c) {
    VkDescriptorBufferInfo infos[gpu::RAIO_BINDING_COUNT];
    VkBufferView views[gpu::RAIO_BINDING_COUNT];
    VkWriteDescriptorSet writes[gpu::RAIO_BINDING_COUNT];
    for (std::uint32_t b = 0; b < gpu::RAIO_BINDING_COUNT; ++b) {
      writes[b] = {};
      writes[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
      writes[b].dstSet = set;
      writes[b].dstBinding = b;
      writes[b].descriptorCount = 1;
      writes[b].descriptorType = descriptor_type(b);
      if (writes[b].descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
        views[b] = c[b].view;
        writes[b].pTexelBufferView = &views[b];
      } else {
        infos[b] = {c[b].buffer, 0, c[b].range};
        writes[b].pBufferInfo = &infos[b];
      }
    }
    vkUpdateDescriptorSets(ctx_->device(), gpu::RAIO_BINDING_COUNT, writes, 0, nullptr);
  }

  // fp.flags with the features this scene and graph cannot serve cleared, so no kernel reads
  // a dummy binding as if it held data.
  std::uint32_t spec_flags(const RenderGraph& rg, const gpu::FrameParams& fp) const {
    std::uint32_t f = fp.flags;
    if (rg.graph.buffer_at(gpu::RAIO_BIND_AOV) == kNoBuffer) f &= ~gpu::RAIO_FLAG_WRITE_AOV;
    if (!scene_.has_normals || rg.graph.buffer_at(gpu::RAIO_BIND_NORMALS) == kNoBuffer) f &= ~gpu::RAIO_FLAG_HAS_NORMALS;
    if (scene_.node_count == 0 || rg.graph.buffer_at(gpu::RAIO_BIND_NODES) == kNoBuffer) f &= ~gpu::RAIO_FLAG_USE_BVH;
    if (!scene_.shading_materials || !scene_.uvs || rg.graph.buffer_at(gpu::RAIO_BIND_UVS) == kNoBuffer)
      f &= ~gpu::RAIO_FLAG_SHADING_INPUTS;
    if (!scene_.colors || rg.graph.buffer_at(gpu::RAIO_BIND_COLORS) == kNoBuffer) f &= ~gpu::RAIO_FLAG_HAS_COLORS;
    if (!scene_.tangents || rg.graph.buffer_at(gpu::RAIO_BIND_TANGENTS) == kNoBuffer) f &= ~gpu::RAIO_FLAG_HAS_TANGENTS;
    return f;
  }

  std::shared_ptr<Context> ctx_;
  DeviceProfile profile_;
  Pipelines pipelines_;
  TimestampPool stamps_;
  CommandSlot slot_;
  VkDescriptorPool dpool_ = VK_NULL_HANDLE;
  std::size_t pool_sets_ = 0;
  std::vector<VkDescriptorSet> sets_;       // distinct sets of the current graph
  std::vector<VkDescriptorSet> pass_sets_;  // by PassId
  Buffer dummy_, dummy_read_, camera_;
  TexelView dummy_texels_, dummy_words_;
  SceneBuffers scene_;
  std::vector<Transient> transients_;  // by BufferId
  std::vector<VkBuffer> physical_;     // by BufferId
  DeviceFilm film_;
  FrameSetup setup_;
  Transfers transfers_;
  mutable std::future<void> warmup_;  // the frame's pipeline compile
};

}  // namespace

std::unique_ptr<Backend> make_vulkan_backend(const VulkanOptions& options) {
  return std::make_unique<VulkanBackend>(options);
}

}  // namespace raio::vk
