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
// Per tile pixel, every wavefront buffer: film, AOV, two ray queues, hits (+ shadows per light).
constexpr std::size_t kPixelBytes = sizeof(glm::vec4) + sizeof(gpu::AovItem) + 2 * sizeof(gpu::RayItem) + sizeof(gpu::HitItem);
// Samples per submit: bounds the timestamp pool and keeps 32-bit device totals from wrapping.
constexpr std::uint32_t kMaxSamplesPerSubmit = 64;
constexpr std::size_t kPreferredTilePixels = std::size_t(1) << 17;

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

struct TileBuffers {
  Buffer film, aov, rays[2], hits, shadows;
  TexelView film_texels, ray_texels[2], hit_texels, shadow_texels;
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
    dummy_words_ = TexelView(ctx_, dummy_, VK_FORMAT_R32_UINT, 4);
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

  std::size_t max_tile_pixels(std::uint32_t light_count) const override {
    const std::size_t range = ctx_.limits().maxStorageBufferRange;
    const std::size_t lights = std::max<std::uint32_t>(light_count, 1);
    // The largest per-pixel buffer must fit one descriptor range.
    std::size_t n = range / std::max(sizeof(gpu::RayItem), lights * sizeof(gpu::ShadowItem));
    // And its texel view the texel limit.
    n = std::min<std::size_t>(n, std::size_t(ctx_.limits().maxTexelBufferElements) * kTexelBytes /
                                     std::max(sizeof(gpu::RayItem), lights * sizeof(gpu::ShadowItem)));
    n = std::min<std::size_t>(n, std::size_t(ctx_.limits().maxComputeWorkGroupCount[0]) * gpu::RAIO_WORKGROUP_SIZE);
    // And all of them together at most half the device-local heap (the scene needs the rest).
    const std::size_t per_pixel = kPixelBytes + lights * sizeof(gpu::ShadowItem);
    if (ctx_.info().device_local_bytes > 0) n = std::min<std::size_t>(n, ctx_.info().device_local_bytes / 2 / per_pixel);
    // raygen's block order divides slot indices in float: exact below 2^24.
    n = std::min<std::size_t>(n, std::size_t(1) << 24);
    // Smaller than the limits allow: a 128 Ki-pixel tile's wavefront (~25 MB) is faulted in
    // once and reused by the frame's other tiles (an eighth of the first-touch page faults of
    // a 1 Mi-pixel tile) and stays closer in cache; 64 Ki-512 Ki measured in docs/vulkan.md.
    n = std::min<std::size_t>(n, kPreferredTilePixels);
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
    LightBlock block{};
    std::copy_n(s.lights.begin(), std::min<std::size_t>(s.lights.size(), gpu::RAIO_MAX_LIGHTS), block.lights);
    block.sky = s.sky;
    scene_.lights = make_scene_buffer("lights", &block, sizeof block, VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT);
    load_shading_inputs(s);
    scene_.triangle_count = static_cast<std::uint32_t>(s.triangles.size());
    scene_.node_count = static_cast<std::uint32_t>(s.nodes.size());
    scene_.light_count = static_cast<std::uint32_t>(s.lights.size());
    scene_.has_normals = !s.normals.empty();
    sets_dirty_ = true;
  }

  void render_tile(const RenderGraph& rg, const gpu::FrameParams& fp, std::uint32_t samples, const gpu::Camera& camera,
                   TileTarget target, std::vector<PassTime>& timings) override {
    const FrameGraph& g = rg.graph;
    const std::size_t n = fp.tile_pixels;
    if (n == 0 || samples == 0) return;
    if (fp.light_count > scene_.light_count || fp.light_count > gpu::RAIO_MAX_LIGHTS)
      throw Error("vulkan", "frame asks for " + std::to_string(fp.light_count) + " lights, the scene has " +
                                std::to_string(scene_.light_count));
    if (n > max_tile_pixels(fp.light_count))
      throw Error("vulkan", "tile of " + std::to_string(n) + " pixels exceeds the device limit of " +
                                std::to_string(max_tile_pixels(fp.light_count)));
    ensure_tile(n, fp.light_count);
    std::memcpy(camera_.mapped(), &camera, sizeof camera);
    std::memcpy(tile_.film.mapped(), target.film, n * sizeof(glm::vec4));

    RecordTarget rt;
    rt.cmd = slot_.cmd();
    rt.pipelines = &pipelines_;
    rt.stamps = &stamps_;
    rt.sets[0] = sets_[0];
    rt.sets[1] = sets_[1];
    rt.counters = counters_.get();
    rt.dispatch = dispatch_.get();
    rt.spec_flags = spec_flags(rg, fp);
    rt.dispatch_ranges = dispatch_ranges_;
    rt.physical = physical_buffers(rg);

    std::vector<PassTime> sums(g.pass_count());
    const std::uint64_t slots = std::uint64_t(n) * std::max<std::uint32_t>(fp.light_count, 1);
    const std::uint32_t chunk =
        std::max<std::uint32_t>(1, std::min<std::uint64_t>(kMaxSamplesPerSubmit, std::numeric_limits<std::uint32_t>::max() / slots));
    for (std::uint32_t done = 0; done < samples;) {
      const std::uint32_t run = std::min(chunk, samples - done);
      gpu::FrameParams cfp = fp;
      cfp.sample_index = fp.sample_index + done;
      submit_chunk(rg, cfp, run, rt, sums);
      done += run;
    }
    std::memcpy(target.film, tile_.film.mapped(), n * sizeof(glm::vec4));
    if (target.aov && rg.aov != kNoBuffer && fp.sample_index == 0 && (fp.flags & gpu::RAIO_FLAG_WRITE_AOV))
      std::memcpy(target.aov, tile_.aov.mapped(), n * sizeof(gpu::AovItem));
    for (PassId pid : g.order()) {
      PassTime& pt = sums[pid];
      pt.pass = g.pass(pid).name;
      pt.stage = g.pass(pid).stage;
      pt.bytes = pt.items * g.bytes_per_item(pid);
      timings.push_back(pt);
    }
  }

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
    RAIO_VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, slot_.fence()));
    RAIO_VK_CHECK(vkWaitForFences(ctx_.device(), 1, slot_.fence_ptr(), VK_TRUE, std::numeric_limits<std::uint64_t>::max()));
    RAIO_VK_CHECK(vkResetFences(ctx_.device(), 1, slot_.fence_ptr()));

    // The one readback of the chunk: timestamps and the device's item totals.
    const std::vector<std::uint64_t> ticks = stamps_.read(rec.stamp_count);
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

  // Textures and per-triangle material inputs, as texel buffers (RAIO_FLAG_SHADING_INPUTS).
  void load_shading_inputs(const PreparedScene& s) {
    auto texels = [&](const char* what, const auto& v, Buffer& buf, TexelView& view) {
      buf = make_scene_buffer(what, v.data(), v.size() * sizeof(v[0]), kTexels);
      if (buf) view = TexelView(ctx_, buf);
    };
    scene_.pool = make_scene_buffer("texel pool", s.textures.words.data(), s.textures.words.size() * 4, kTexels, 4);
    if (scene_.pool) scene_.pool_words = TexelView(ctx_, scene_.pool, VK_FORMAT_R32_UINT, 4);
    texels("texture refs", s.textures.refs, scene_.texture_refs, scene_.texture_ref_texels);
    texels("shading materials", s.shading_materials, scene_.shading_materials, scene_.shading_material_texels);
    texels("uvs", s.uvs, scene_.uvs, scene_.uv_texels);
    texels("colors", s.colors, scene_.colors, scene_.color_texels);
    texels("tangents", s.tangents, scene_.tangents, scene_.tangent_texels);
  }

  Buffer make_scene_buffer(const char* what, const void* data, std::size_t bytes, VkBufferUsageFlags usage,
                           std::size_t texel_bytes = kTexelBytes) {
    if (bytes == 0) return {};
    const std::size_t limit = usage == kTexels ? std::size_t(ctx_.limits().maxTexelBufferElements) * texel_bytes
                              : usage == kStorage ? ctx_.limits().maxStorageBufferRange
                                                  : ctx_.limits().maxUniformBufferRange;
    if (bytes > limit)
      throw Error("vulkan", std::string("scene ") + what + " take " + std::to_string(bytes) +
                                " bytes, more than this device allows for one binding (" + std::to_string(limit) + ")");
    Buffer b(ctx_, bytes, usage, Placement::device);
    upload(ctx_, slot_.pool(), b, data, bytes);
    return b;
  }

  void ensure_tile(std::size_t n, std::uint32_t lights) {
    if (tile_.pixels >= n && tile_.lights >= lights && !sets_dirty_) return;
    if (tile_.pixels < n || tile_.lights < lights) {
      vkDeviceWaitIdle(ctx_.device());
      const std::size_t l = std::max<std::uint32_t>(lights, 1);
      { TileBuffers old = std::move(tile_); }  // views go before their buffers
      tile_.film = Buffer(ctx_, n * sizeof(glm::vec4), kWavefront, Placement::host);
      tile_.aov = Buffer(ctx_, n * sizeof(gpu::AovItem), kStorage, Placement::host);
      for (auto& r : tile_.rays) r = Buffer(ctx_, n * sizeof(gpu::RayItem), kWavefront, Placement::device);
      tile_.hits = Buffer(ctx_, n * sizeof(gpu::HitItem), kWavefront, Placement::device);
      tile_.shadows = Buffer(ctx_, n * l * sizeof(gpu::ShadowItem), kWavefront, Placement::device);
      tile_.film_texels = TexelView(ctx_, tile_.film);
      for (int p = 0; p < 2; ++p) tile_.ray_texels[p] = TexelView(ctx_, tile_.rays[p]);
      tile_.hit_texels = TexelView(ctx_, tile_.hits);
      tile_.shadow_texels = TexelView(ctx_, tile_.shadows);
      tile_.pixels = n;
      tile_.lights = lights;
    }
    write_sets();
    sets_dirty_ = false;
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
      by_binding[gpu::RAIO_BIND_FILM] = &tile_.film;
      by_binding[gpu::RAIO_BIND_AOV] = &tile_.aov;
      by_binding[gpu::RAIO_BIND_RAYS_IN] = &tile_.rays[p];
      by_binding[gpu::RAIO_BIND_RAYS_OUT] = &tile_.rays[1 - p];
      by_binding[gpu::RAIO_BIND_HITS] = &tile_.hits;
      by_binding[gpu::RAIO_BIND_SHADOWS] = &tile_.shadows;
      by_binding[gpu::RAIO_BIND_COUNTERS] = &counters_;
      by_binding[gpu::RAIO_BIND_DISPATCH] = &dispatch_;
      views[gpu::RAIO_BIND_FILM_TEXELS] = tile_.film_texels.get();
      views[gpu::RAIO_BIND_RAYS_IN_TEXELS] = tile_.ray_texels[p].get();
      views[gpu::RAIO_BIND_HITS_TEXELS] = tile_.hit_texels.get();
      views[gpu::RAIO_BIND_SHADOWS_TEXELS] = tile_.shadow_texels.get();
      // The pool's R32_UINT view has no dummy of its format: a 1-word pool stands in.
      views[gpu::RAIO_BIND_TEXEL_POOL] = scene_.pool_words.get() ? scene_.pool_words.get() : dummy_words_.get();
      views[gpu::RAIO_BIND_SHADING_MATERIALS] = or_dummy_view(scene_.shading_material_texels);
      views[gpu::RAIO_BIND_TEXTURE_REFS] = or_dummy_view(scene_.texture_ref_texels);
      views[gpu::RAIO_BIND_UVS] = or_dummy_view(scene_.uv_texels);
      views[gpu::RAIO_BIND_COLORS] = or_dummy_view(scene_.color_texels);
      views[gpu::RAIO_BIND_TANGENTS] = or_dummy_view(scene_.tangent_texels);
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
    if (!scene_.shading_materials || !scene_.uvs) f &= ~gpu::RAIO_FLAG_SHADING_INPUTS;
    if (!scene_.colors) f &= ~gpu::RAIO_FLAG_HAS_COLORS;
    if (!scene_.tangents) f &= ~gpu::RAIO_FLAG_HAS_TANGENTS;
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
    set(rg.film, tile_.film);
    set(rg.aov, tile_.aov);
    set(rg.rays[0], tile_.rays[0]);
    set(rg.rays[1], tile_.rays[1]);
    set(rg.hits, tile_.hits);
    set(rg.shadows, tile_.shadows);
    set(rg.texel_pool, scene_.pool);
    set(rg.texture_refs, scene_.texture_refs);
    set(rg.shading_materials, scene_.shading_materials);
    set(rg.uvs, scene_.uvs);
    set(rg.colors, scene_.colors);
    set(rg.tangents, scene_.tangents);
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
  TexelView dummy_texels_, dummy_words_;
  SceneBuffers scene_;
  TileBuffers tile_;
  bool sets_dirty_ = true;
};

}  // namespace

std::unique_ptr<Backend> make_vulkan_backend(const VulkanOptions& options) {
  return std::make_unique<VulkanBackend>(options);
}

}  // namespace raio::vk
