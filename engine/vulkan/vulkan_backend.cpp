#include "vulkan_backend.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>
#include <thread>

#include "buffer.h"
#include "command_slot.h"
#include "context.h"
#include "device_film.h"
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

// How many contiguous ranges of workgroups the device splits one dispatch into. lavapipe
// gives each of its threads one T-th of a dispatch, in order (lp_cs_tpool.c), T being
// LP_NUM_THREADS or else the CPU count (lp_screen.c); raygen deals rows over the T ranges so
// no thread gets only the costly band of a tile. A GPU schedules workgroups dynamically: 1.
std::uint32_t dispatch_ranges(const DeviceInfo& d) {
  if (d.name.find("llvmpipe") == std::string::npos) return 1;
  std::uint32_t t = std::thread::hardware_concurrency();
  if (const char* env = std::getenv("LP_NUM_THREADS")) {
    std::string_view v(env);
    std::uint32_t n = 0;
    auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
    if (ec == std::errc() && end == v.data() + v.size()) t = n;
  }
  return std::clamp<std::uint32_t>(t, 1, 32);
}

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr VkBufferUsageFlags kTexels = VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
// Written by one pass, read by a later one through a texel view.
constexpr VkBufferUsageFlags kWavefront = kStorage | kTexels;
constexpr std::size_t kTexelBytes = 16;
// Per tile pixel, every wavefront queue: two ray queues, hits (+ shadows per light).
constexpr std::size_t kPixelBytes = 2 * sizeof(gpu::RayItem) + sizeof(gpu::HitItem);
// Per region pixel: the film and its AOVs.
constexpr std::size_t kFilmPixelBytes = sizeof(glm::vec4) + sizeof(gpu::AovItem);
// Samples per submit: bounds the timestamp pool and keeps 32-bit device totals from wrapping.
constexpr std::uint32_t kMaxSamplesPerSubmit = 64;
constexpr std::size_t kPreferredTilePixels = std::size_t(1) << 17;
// Below this a tile's fixed costs (a submit, a fence, ~6 dispatches) outweigh its work.
constexpr std::size_t kMinTilePixels = std::size_t(1) << 12;

struct SceneBuffers {
  Buffer triangles, nodes, normals, materials, lights;
  TexelView triangle_texels, node_texels, material_texels;
  std::uint32_t triangle_count = 0, node_count = 0, light_count = 0;
  bool has_normals = false;
};

// The wavefront queues of one tile: sized by the graph's capacity, reused by every tile.
struct TileBuffers {
  Buffer rays[2], hits, shadows;
  TexelView ray_texels[2], hit_texels, shadow_texels;
  std::size_t pixels = 0;
  std::uint32_t lights = 0;
};

class VulkanBackend final : public Backend {
 public:
  explicit VulkanBackend(const VulkanOptions& o)
      : ctx_(o.device, o.validation),
        pipelines_(ctx_),
        stamps_(ctx_),
        slot_(ctx_, false),
        dispatch_ranges_(dispatch_ranges(ctx_.info())) {
    VkDescriptorPoolSize sizes[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 0},
                                     {VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 0},
                                     {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 0}};
    for (std::uint32_t b = 0; b < gpu::RAIO_BINDING_COUNT; ++b)
      for (auto& sz : sizes)
        if (sz.type == descriptor_type(b)) sz.descriptorCount += 2;  // two sets
    VkDescriptorPoolCreateInfo dpi{};
    dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    dpi.maxSets = 2;
    dpi.poolSizeCount = 3;
    dpi.pPoolSizes = sizes;
    RAIO_VK_CHECK(vkCreateDescriptorPool(ctx_.device(), &dpi, nullptr, &dpool_));
    VkDescriptorSetLayout layouts[2] = {pipelines_.set_layout(), pipelines_.set_layout()};
    VkDescriptorSetAllocateInfo dai{};
    dai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    dai.descriptorPool = dpool_;
    dai.descriptorSetCount = 2;
    dai.pSetLayouts = layouts;
    RAIO_VK_CHECK(vkAllocateDescriptorSets(ctx_.device(), &dai, sets_));

    dummy_ = Buffer(ctx_, 256, kWavefront | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, Placement::device);
    dummy_texels_ = TexelView(ctx_, dummy_);
    camera_ = Buffer(ctx_, sizeof(gpu::Camera), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, Placement::host);
    counters_ = Buffer(ctx_, gpu::RAIO_COUNTER_WORDS * sizeof(std::uint32_t), kStorage, Placement::host);
    dispatch_ = Buffer(ctx_, gpu::RAIO_MAX_TRACKED_BOUNCES * sizeof(VkDispatchIndirectCommand),
                       kStorage | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT, Placement::device);
  }

  ~VulkanBackend() override {
    vkDeviceWaitIdle(ctx_.device());
    vkDestroyDescriptorPool(ctx_.device(), dpool_, nullptr);
  }

  std::string name() const override { return "vulkan"; }
  std::string device() const override {
    const DeviceInfo& d = ctx_.info();
    return d.name + " (" + d.type + ", " + d.driver + ", Vulkan " + d.api_version + ")";
  }

  std::string id() const override { return "vulkan:" + std::to_string(ctx_.info().index); }

  TileLimits tile_limits(std::uint32_t light_count) const override {
    TileLimits t;
    t.max_pixels = max_tile_pixels(light_count);
    // Smaller than the limits allow: a 128 Ki-pixel tile's wavefront (~25 MB) is faulted in
    // once and reused by the frame's other tiles and stays closer in cache (64 Ki-512 Ki
    // measured in docs/vulkan.md).
    t.preferred_pixels = std::min(t.max_pixels, kPreferredTilePixels);
    t.min_pixels = std::min(t.max_pixels, kMinTilePixels);
    const std::size_t range = ctx_.limits().maxStorageBufferRange;
    std::size_t film = range / sizeof(gpu::AovItem);  // AOVs are the largest per-pixel record
    film = std::min<std::size_t>(film, ctx_.limits().maxTexelBufferElements);  // the film's texel view
    if (ctx_.info().device_local_bytes > 0)
      film = std::min<std::size_t>(film, ctx_.info().device_local_bytes / 4 / kFilmPixelBytes);
    t.max_film_pixels = film;
    return t;
  }

  std::size_t max_tile_pixels(std::uint32_t light_count) const {
    const std::size_t range = ctx_.limits().maxStorageBufferRange;
    const std::size_t lights = std::max<std::uint32_t>(light_count, 1);
    // The largest per-pixel buffer must fit one descriptor range.
    std::size_t n = range / std::max(sizeof(gpu::RayItem), lights * sizeof(gpu::ShadowItem));
    // And its texel view the texel limit.
    n = std::min<std::size_t>(n, std::size_t(ctx_.limits().maxTexelBufferElements) * kTexelBytes /
                                     std::max(sizeof(gpu::RayItem), lights * sizeof(gpu::ShadowItem)));
    n = std::min<std::size_t>(n, std::size_t(ctx_.limits().maxComputeWorkGroupCount[0]) * gpu::RAIO_WORKGROUP_SIZE);
    // And all of them together at most a quarter of the device-local heap (the film and the
    // scene need the rest).
    const std::size_t per_pixel = kPixelBytes + lights * sizeof(gpu::ShadowItem);
    if (ctx_.info().device_local_bytes > 0) n = std::min<std::size_t>(n, ctx_.info().device_local_bytes / 4 / per_pixel);
    // raygen's block order divides slot indices in float: exact below 2^21 rows (exact_div.h).
    n = std::min<std::size_t>(n, std::size_t(1) << 21);
    return n;
  }

  void load_scene(const PreparedScene& s) override {
    vkDeviceWaitIdle(ctx_.device());
    { SceneBuffers old = std::move(scene_); }  // views go before their buffers
    scene_ = SceneBuffers{};
    // kernels/lane_traverse.glsl packs a node reference as child_or_first << 8 | count.
    for (const gpu::BvhNode& nd : s.nodes)
      if (nd.count > 255 || nd.child_or_first >= (1u << 24))
        throw Error("vulkan", "BVH node with " + std::to_string(nd.count) + " triangles at index " +
                                  std::to_string(nd.child_or_first) + " exceeds the traversal's 8/24-bit packing");
    scene_.triangles = make_scene_buffer("triangles", s.triangles.data(), s.triangles.size() * sizeof(gpu::Triangle), kTexels);
    scene_.nodes = make_scene_buffer("bvh nodes", s.nodes.data(), s.nodes.size() * sizeof(gpu::BvhNode), kTexels);
    scene_.normals =
        make_scene_buffer("normals", s.normals.data(), s.normals.size() * sizeof(gpu::TriangleNormals), kStorage);
    scene_.materials =
        make_scene_buffer("materials", s.materials.data(), s.materials.size() * sizeof(gpu::Material), kTexels);
    if (scene_.triangles) scene_.triangle_texels = TexelView(ctx_, scene_.triangles);
    if (scene_.nodes) scene_.node_texels = TexelView(ctx_, scene_.nodes);
    if (scene_.materials) scene_.material_texels = TexelView(ctx_, scene_.materials);
    // A uniform block of RAIO_MAX_LIGHTS lights: the shader's static size, zeros past the scene's.
    std::vector<gpu::Light> lights(gpu::RAIO_MAX_LIGHTS, gpu::Light{});
    std::copy_n(s.lights.begin(), std::min<std::size_t>(s.lights.size(), gpu::RAIO_MAX_LIGHTS), lights.begin());
    scene_.lights = make_scene_buffer("lights", lights.data(), lights.size() * sizeof(gpu::Light),
                                      VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    scene_.triangle_count = static_cast<std::uint32_t>(s.triangles.size());
    scene_.node_count = static_cast<std::uint32_t>(s.nodes.size());
    scene_.light_count = static_cast<std::uint32_t>(s.lights.size());
    scene_.has_normals = !s.normals.empty();
    sets_dirty_ = true;
  }

  void begin_frame(const FrameSetup& setup) override {
    const RenderGraph& rg = *setup.graph;
    const std::size_t capacity = rg.graph.buffer(rg.film).capacity;
    const std::size_t film_pixels = setup.host->region.pixels();
    const TileLimits limits = tile_limits(setup.fp.light_count);
    if (setup.fp.light_count > scene_.light_count || setup.fp.light_count > gpu::RAIO_MAX_LIGHTS)
      throw Error("vulkan", "frame asks for " + std::to_string(setup.fp.light_count) + " lights, the scene has " +
                                std::to_string(scene_.light_count));
    if (film_pixels > limits.max_film_pixels || capacity < film_pixels)
      throw Error("vulkan", "a frame region of " + std::to_string(film_pixels) + " pixels exceeds this device's film limit of " +
                                std::to_string(limits.max_film_pixels));
    const std::size_t tile = tile_capacity(rg);
    if (tile > limits.max_pixels)
      throw Error("vulkan", "tiles of " + std::to_string(tile) + " pixels exceed the device limit of " +
                                std::to_string(limits.max_pixels));
    setup_ = setup;
    ensure_tile(tile, setup.fp.light_count);
    if (film_.ensure(ctx_, film_pixels, rg.aov != kNoBuffer)) sets_dirty_ = true;
    if (sets_dirty_) {
      write_sets();
      sets_dirty_ = false;
    }
    std::memcpy(camera_.mapped(), &setup.camera, sizeof setup.camera);
    transfers_.to_device += sizeof setup.camera;
    slot_.run(ctx_, [&](VkCommandBuffer cmd) { film_.clear(cmd); });
  }

  void render_tiles(std::span<const PixelRect> tiles, std::uint32_t first_sample, std::uint32_t samples,
                    std::vector<PassTime>& timings, const std::function<void(std::uint64_t)>& on_work) override {
    const RenderGraph& rg = *setup_.graph;
    const FrameGraph& g = rg.graph;
    const std::size_t capacity = tile_capacity(rg);
    RecordTarget rt;
    rt.cmd = slot_.cmd();
    rt.pipelines = &pipelines_;
    rt.stamps = &stamps_;
    rt.sets[0] = sets_[0];
    rt.sets[1] = sets_[1];
    rt.counters = counters_.get();
    rt.dispatch = dispatch_.get();
    rt.spec_flags = spec_flags(rg, setup_.fp);
    rt.dispatch_ranges = dispatch_ranges_;
    rt.physical = physical_buffers(rg);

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
    const bool aov = setup_.graph->aov != kNoBuffer && (setup_.fp.flags & gpu::RAIO_FLAG_WRITE_AOV);
    transfers_.to_host += film_.to_host(ctx_, slot_, tiles, *setup_.host, aov);
  }

  void upload(std::span<const PixelRect> tiles) override {
    transfers_.to_device += film_.to_device(ctx_, slot_, tiles, *setup_.host);
  }

  Transfers transfers() const override { return transfers_; }

 private:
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
    ctx_.submit(si, slot_.fence());
    RAIO_VK_CHECK(vkWaitForFences(ctx_.device(), 1, slot_.fence_ptr(), VK_TRUE, std::numeric_limits<std::uint64_t>::max()));
    RAIO_VK_CHECK(vkResetFences(ctx_.device(), 1, slot_.fence_ptr()));

    // The one readback of the chunk: timestamps and the device's item totals.
    const std::vector<std::uint64_t> ticks = stamps_.read(rec.stamp_count);
    transfers_.to_host += rec.stamp_count * sizeof(std::uint64_t) + gpu::RAIO_COUNTER_WORDS * sizeof(std::uint32_t);
    for (std::size_t i = 0; i < rec.stamp_pass.size(); ++i) sums[rec.stamp_pass[i]].ms += stamps_.delta_ms(ticks[i], ticks[i + 1]);
    const auto* counters = static_cast<const std::uint32_t*>(counters_.mapped());
    for (PassId pid : rg.graph.order()) {
      const PassDecl& p = rg.graph.pass(pid);
      std::uint64_t items = 0;
      switch (p.kernel) {
        case Kernel::intersect:
        case Kernel::shade: items = counters[gpu::RAIO_COUNTER_RAY_TOTAL + p.bounce]; break;
        case Kernel::occlude: items = counters[gpu::RAIO_COUNTER_SHADOW_TOTAL + p.bounce]; break;
        default: items = std::uint64_t(fp.tile_pixels) * samples; break;  // one per tile pixel
      }
      sums[pid].items += items;
    }
  }

  Buffer make_scene_buffer(const char* what, const void* data, std::size_t bytes, VkBufferUsageFlags usage) {
    if (bytes == 0) return {};
    const std::size_t limit = usage == kTexels ? std::size_t(ctx_.limits().maxTexelBufferElements) * kTexelBytes
                              : usage == kStorage ? ctx_.limits().maxStorageBufferRange
                                                  : ctx_.limits().maxUniformBufferRange;
    if (bytes > limit)
      throw Error("vulkan", std::string("scene ") + what + " take " + std::to_string(bytes) +
                                " bytes, more than this device allows for one binding (" + std::to_string(limit) + ")");
    Buffer b(ctx_, bytes, usage, Placement::device);
    vk::upload(ctx_, slot_.pool(), b, data, bytes);
    transfers_.to_device += bytes;
    return b;
  }

  // Queue capacity of the graph's tiles (its ray queue), the film's being the region's.
  static std::size_t tile_capacity(const RenderGraph& rg) {
    return rg.rays[0] != kNoBuffer ? rg.graph.buffer(rg.rays[0]).capacity : rg.graph.buffer(rg.film).capacity;
  }

  void ensure_tile(std::size_t n, std::uint32_t lights) {
    if (tile_.pixels >= n && tile_.lights >= lights) return;
    vkDeviceWaitIdle(ctx_.device());
    const std::size_t l = std::max<std::uint32_t>(lights, 1);
    n = std::max<std::size_t>(n, 1);
    { TileBuffers old = std::move(tile_); }  // views go before their buffers
    for (auto& r : tile_.rays) r = Buffer(ctx_, n * sizeof(gpu::RayItem), kWavefront, Placement::device);
    tile_.hits = Buffer(ctx_, n * sizeof(gpu::HitItem), kWavefront, Placement::device);
    tile_.shadows = Buffer(ctx_, n * l * sizeof(gpu::ShadowItem), kWavefront, Placement::device);
    for (int p = 0; p < 2; ++p) tile_.ray_texels[p] = TexelView(ctx_, tile_.rays[p]);
    tile_.hit_texels = TexelView(ctx_, tile_.hits);
    tile_.shadow_texels = TexelView(ctx_, tile_.shadows);
    tile_.pixels = n;
    tile_.lights = lights;
    sets_dirty_ = true;
  }

  void write_sets() {
    auto or_dummy = [&](const Buffer& b) -> const Buffer& { return b ? b : dummy_; };
    auto or_dummy_view = [&](const TexelView& v) { return v.get() ? v.get() : dummy_texels_.get(); };
    for (int p = 0; p < 2; ++p) {
      const Buffer* by_binding[gpu::RAIO_BINDING_COUNT] = {};
      VkBufferView views[gpu::RAIO_BINDING_COUNT] = {};
      views[gpu::RAIO_BIND_TRIANGLES] = or_dummy_view(scene_.triangle_texels);
      views[gpu::RAIO_BIND_NODES] = or_dummy_view(scene_.node_texels);
      by_binding[gpu::RAIO_BIND_NORMALS] = &or_dummy(scene_.normals);
      views[gpu::RAIO_BIND_MATERIALS] = or_dummy_view(scene_.material_texels);
      by_binding[gpu::RAIO_BIND_LIGHTS] = &or_dummy(scene_.lights);
      by_binding[gpu::RAIO_BIND_CAMERA] = &camera_;
      by_binding[gpu::RAIO_BIND_FILM] = &film_.film();
      by_binding[gpu::RAIO_BIND_AOV] = &film_.aov();
      by_binding[gpu::RAIO_BIND_RAYS_IN] = &tile_.rays[p];
      by_binding[gpu::RAIO_BIND_RAYS_OUT] = &tile_.rays[1 - p];
      by_binding[gpu::RAIO_BIND_HITS] = &tile_.hits;
      by_binding[gpu::RAIO_BIND_SHADOWS] = &tile_.shadows;
      by_binding[gpu::RAIO_BIND_COUNTERS] = &counters_;
      by_binding[gpu::RAIO_BIND_DISPATCH] = &dispatch_;
      views[gpu::RAIO_BIND_FILM_TEXELS] = film_.film_texels().get();
      views[gpu::RAIO_BIND_RAYS_IN_TEXELS] = tile_.ray_texels[p].get();
      views[gpu::RAIO_BIND_HITS_TEXELS] = tile_.hit_texels.get();
      views[gpu::RAIO_BIND_SHADOWS_TEXELS] = tile_.shadow_texels.get();
      VkDescriptorBufferInfo infos[gpu::RAIO_BINDING_COUNT];
      VkWriteDescriptorSet writes[gpu::RAIO_BINDING_COUNT];
      for (std::uint32_t b = 0; b < gpu::RAIO_BINDING_COUNT; ++b) {
        writes[b] = {};
        writes[b].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[b].dstSet = sets_[p];
        writes[b].dstBinding = b;
        writes[b].descriptorCount = 1;
        writes[b].descriptorType = descriptor_type(b);
        if (writes[b].descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
          if (!views[b]) throw Error("vulkan", "binding " + std::to_string(b) + " has no texel view");
          writes[b].pTexelBufferView = &views[b];
        } else {
          if (!by_binding[b]) throw Error("vulkan", "binding " + std::to_string(b) + " has no buffer");
          infos[b] = {by_binding[b]->get(), 0, by_binding[b]->size()};
          writes[b].pBufferInfo = &infos[b];
        }
      }
      vkUpdateDescriptorSets(ctx_.device(), gpu::RAIO_BINDING_COUNT, writes, 0, nullptr);
    }
  }

  // fp.flags with the features this scene and graph cannot serve cleared, so no kernel reads
  // a dummy binding as if it held data.
  std::uint32_t spec_flags(const RenderGraph& rg, const gpu::FrameParams& fp) const {
    std::uint32_t f = fp.flags;
    if (rg.aov == kNoBuffer) f &= ~gpu::RAIO_FLAG_WRITE_AOV;
    if (!scene_.has_normals) f &= ~gpu::RAIO_FLAG_HAS_NORMALS;
    if (scene_.node_count == 0) f &= ~gpu::RAIO_FLAG_USE_BVH;
    return f;
  }

  std::vector<VkBuffer> physical_buffers(const RenderGraph& rg) const {
    std::vector<VkBuffer> v(rg.graph.buffer_count(), dummy_.get());
    auto set = [&](BufferId id, const Buffer& b) {
      if (id != kNoBuffer && b) v[id] = b.get();
    };
    set(rg.triangles, scene_.triangles);
    set(rg.nodes, scene_.nodes);
    set(rg.normals, scene_.normals);
    set(rg.materials, scene_.materials);
    set(rg.lights, scene_.lights);
    set(rg.film, film_.film());
    set(rg.aov, film_.aov());
    set(rg.rays[0], tile_.rays[0]);
    set(rg.rays[1], tile_.rays[1]);
    set(rg.hits, tile_.hits);
    set(rg.shadows, tile_.shadows);
    return v;
  }

  Context ctx_;
  Pipelines pipelines_;
  TimestampPool stamps_;
  CommandSlot slot_;
  std::uint32_t dispatch_ranges_;  // of the device, fixed for the process (dispatch_ranges)
  VkDescriptorPool dpool_ = VK_NULL_HANDLE;
  VkDescriptorSet sets_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
  Buffer dummy_, camera_, counters_, dispatch_;
  TexelView dummy_texels_;
  SceneBuffers scene_;
  TileBuffers tile_;
  DeviceFilm film_;
  FrameSetup setup_;
  Transfers transfers_;
  bool sets_dirty_ = true;
};

}  // namespace

std::unique_ptr<Backend> make_vulkan_backend(const VulkanOptions& options) {
  return std::make_unique<VulkanBackend>(options);
}

}  // namespace raio::vk
