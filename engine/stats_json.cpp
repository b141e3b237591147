#include "stats_json.h"

namespace raio {
namespace {

nlohmann::json stages_json(const std::vector<StageStat>& stages) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& st : stages) out.push_back({{"name", st.name}, {"ms", st.ms}, {"items", st.items}, {"bytes", st.bytes}});
  return out;
}

}  // namespace

nlohmann::json stats_json(const RenderJob& job, const RenderResult& r) {
  const FrameStats& s = r.stats;
  nlohmann::json j;
  j["backend"] = s.backend;
  j["device"] = s.device;
  j["width"] = r.width;
  j["height"] = r.height;
  j["region"] = {{"x", r.region.x}, {"y", r.region.y}, {"width", r.region.w}, {"height", r.region.h}};
  j["spp"] = job.settings.spp;
  j["spp_reached"] = s.spp;
  j["stopped"] = s.stopped;  // "", "time limit" or "interrupted"
  j["frame_ms"] = s.frame_ms;
  j["mrays_per_s"] = s.mrays_per_s();
  j["tiles"] = s.tiles;
  // Summed over devices: device time, so a hybrid frame's stages add up to more than frame_ms.
  j["stages"] = stages_json(s.stages);
  nlohmann::json passes = nlohmann::json::array();
  for (const auto& p : s.passes)
    passes.push_back({{"name", p.pass}, {"stage", p.stage}, {"ms", p.ms}, {"items", p.items}, {"bytes", p.bytes}});
  j["passes"] = passes;
  j["rays"] = {{"primary", s.primary_rays}, {"shadow", s.shadow_rays}, {"reflection", s.reflection_rays}};
  j["bytes_host_device"] = s.bytes_host_device;
  nlohmann::json devices = nlohmann::json::array();
  for (const DeviceStats& d : s.devices)
    devices.push_back({{"name", d.id},
                       {"backend", d.name},
                       {"device", d.device},
                       {"tiles", d.tiles},
                       {"pixels", d.pixels},
                       {"share", d.share},
                       {"busy_ms", d.busy_ms},
                       {"idle_ms", d.idle_ms},
                       {"bytes_host_device", d.transfers.total()},
                       {"bytes_to_host", d.transfers.to_host},
                       {"bytes_to_device", d.transfers.to_device},
                       {"failed", d.failed},
                       {"error", d.error},
                       {"stages", stages_json(d.stages)}});
  j["devices"] = devices;
  j["warnings"] = s.warnings;
  j["triangles"] = job.triangles;
  j["accel"] = job.prepared.uses_bvh ? "bvh" : "list";
  const PreparedScene& p = job.prepared;
  std::uint64_t inputs = p.shading_materials.size() * sizeof(gpu::ShadingMaterial) +
                         p.uvs.size() * sizeof(gpu::TriangleUVs) + p.colors.size() * sizeof(gpu::TriangleColors) +
                         p.tangents.size() * sizeof(gpu::TriangleTangents) + p.textures.refs.size() * sizeof(gpu::TextureRef);
  // Bytes of texels, mip levels included (the 1 KiB sRGB table is not counted).
  j["textures"] = {{"count", p.textures.refs.size()}, {"texel_bytes", p.textures.texel_bytes()},
                   {"pool_bytes", p.textures.words.size() * 4}, {"shading_input_bytes", inputs}};
  // Which of the per-scene kernel features this scene switched on (each a specialization
  // constant on Vulkan): a scene without them runs the kernels untextured scenes always ran.
  j["features"] = {{"shading_inputs", p.varying}, {"hit_filter", p.hit_filter}, {"emissive", p.emissive},
                   {"sky", p.has_sky}, {"vertex_colors", !p.colors.empty()}, {"tangents", !p.tangents.empty()}};
  if (job.prepared.uses_bvh)
    j["bvh"] = {{"build_ms", job.prepared.bvh.build_ms}, {"nodes", job.prepared.bvh.nodes},
                {"leaves", job.prepared.bvh.leaves}, {"depth", job.prepared.bvh.depth},
                {"sah_cost", job.prepared.bvh.sah_cost}};
  return j;
}

}  // namespace raio
