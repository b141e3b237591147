// glTF metallic-roughness materials mapped to the paper's Phong model; the formulas and the
// reasons for them are in docs/materials.md, which this file must keep agreeing with.
#include <algorithm>
#include <cmath>
#include <string>

#include "gltf_internal.h"

namespace raio::gltf {

namespace {

constexpr float min_shininess = 1.0f;
constexpr float max_shininess = 10000.0f;
// At or below this roughness a metal is treated as a perfect mirror (docs/materials.md).
constexpr double mirror_roughness = 0.05;

glm::vec3 mix3(const glm::vec3& a, const glm::vec3& b, float t) { return a + (b - a) * t; }

double unit_factor(double v) { return std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0); }

glm::vec3 read_rgb(const tinygltf::Value& v, const std::string& label) {
  if (!v.IsArray() || v.ArrayLen() != 3)
    fail(label + " must be an array of 3 numbers");
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    const tinygltf::Value& c = v.Get(i);
    if (!c.IsNumber() || !std::isfinite(c.GetNumberAsDouble()))
      fail(label + " must be an array of 3 finite numbers");
    out[i] = to_float(c.GetNumberAsDouble(), label);
  }
  return out;
}

// extras.raio sets Phong fields exactly, for scenes written for this renderer (the paper's
// F9 scene): no round trip through metallic-roughness can reproduce arbitrary Phong values.
std::uint32_t apply_raio_extras(const tinygltf::Value& extras, const std::string& label,
                                gpu::Material& m, std::vector<std::string>& warnings) {
  std::uint32_t fixed = 0;
  if (!extras.IsObject() || !extras.Has("raio")) return fixed;
  const tinygltf::Value& r = extras.Get("raio");
  const std::string rl = label + " extras.raio";
  if (!r.IsObject()) fail(rl + " must be an object");
  for (const std::string& key : r.Keys()) {
    const tinygltf::Value& v = r.Get(key);
    const std::string kl = rl + "." + key;
    if (key == "ambient") {
      m.ambient = read_rgb(v, kl);
      fixed |= gpu::RAIO_FIXED_AMBIENT;
    } else if (key == "diffuse") {
      m.diffuse = read_rgb(v, kl);
      fixed |= gpu::RAIO_FIXED_DIFFUSE;
    } else if (key == "specular") {
      m.specular = read_rgb(v, kl);
      fixed |= gpu::RAIO_FIXED_SPECULAR;
    } else if (key == "mirror") {
      m.mirror = read_rgb(v, kl);
      fixed |= gpu::RAIO_FIXED_MIRROR;
    } else if (key == "shininess") {
      if (!v.IsNumber() || !(v.GetNumberAsDouble() >= 0.0) ||
          !std::isfinite(v.GetNumberAsDouble()))
        fail(kl + " must be a finite number >= 0");
      m.shininess = to_float(v.GetNumberAsDouble(), kl);
      fixed |= gpu::RAIO_FIXED_SHININESS;
    } else {
      warnings.push_back(kl + " is not a known field (ambient, diffuse, specular, shininess, "
                         "mirror); ignored");
    }
  }
  return fixed;
}

const tinygltf::Value* transform_of(const tinygltf::ExtensionMap& ext) {
  auto it = ext.find("KHR_texture_transform");
  return it == ext.end() ? nullptr : &it->second;
}

gpu::ShadingMaterial no_textures() {
  gpu::ShadingMaterial sm{};
  sm.base_texture = sm.metallic_roughness_texture = sm.normal_texture = sm.occlusion_texture =
      sm.emissive_texture = gpu::RAIO_NO_TEXTURE;
  sm.alpha_cutoff = 0.5f;
  sm.normal_scale = 1.0f;
  sm.occlusion_strength = 1.0f;
  return sm;
}

}  // namespace

MappedMaterial default_mapped_material() {
  MappedMaterial mm;
  mm.phong = default_material();
  mm.inputs = no_textures();
  // Raio's grey diffuse as glTF inputs: base 0.8, not metallic; its specular, shininess and
  // mirror stay as default_material() has them when vertex colours tint it.
  mm.inputs.base_color = glm::vec4(0.8f, 0.8f, 0.8f, 1.0f);
  mm.inputs.roughness = 1.0f;
  mm.inputs.fixed_fields = gpu::RAIO_FIXED_SPECULAR | gpu::RAIO_FIXED_SHININESS | gpu::RAIO_FIXED_MIRROR;
  mm.double_sided = true;
  return mm;
}

MappedMaterial map_material(const tinygltf::Material& mat, int index, TextureBinder& textures,
                            std::vector<std::string>& warnings) {
  const std::string label =
      "material " + std::to_string(index) + (mat.name.empty() ? "" : " '" + mat.name + "'");
  const auto& pbr = mat.pbrMetallicRoughness;
  glm::vec3 base(1.0f);
  float base_alpha = 1.0f;
  if (!pbr.baseColorFactor.empty()) {
    if (pbr.baseColorFactor.size() != 4) fail(label + " baseColorFactor must have 4 numbers");
    for (int i = 0; i < 3; ++i)
      base[i] = static_cast<float>(unit_factor(pbr.baseColorFactor[static_cast<std::size_t>(i)]));
    base_alpha = static_cast<float>(unit_factor(pbr.baseColorFactor[3]));
  }
  const auto metallic = static_cast<float>(unit_factor(pbr.metallicFactor));
  const double roughness = unit_factor(pbr.roughnessFactor);

  gpu::Material m{};
  m.diffuse = base * (1.0f - metallic);
  m.specular = mix3(glm::vec3(0.04f), base, metallic);
  // Blinn-Phong/Beckmann correspondence s = 2/alpha^2 - 2 with alpha = roughness^2 (the
  // glTF convention); roughness 1 gives s = 0, clamped up to 1.
  const double alpha = roughness * roughness;
  const double s = alpha > 0.0 ? 2.0 / (alpha * alpha) - 2.0 : double(max_shininess);
  m.shininess = static_cast<float>(std::clamp(s, double(min_shininess), double(max_shininess)));
  m.mirror = roughness <= mirror_roughness ? base * metallic : glm::vec3(0.0f);
  // The ambient term reflects the frame's ambient light with the whole BRDF's albedo: the
  // diffuse part plus the glossy lobe's (energy-normalized, so its weight); a mirror's lobe
  // is its traced reflection instead. So a rough metal under --ambient env is not black.
  m.ambient = m.mirror == glm::vec3(0.0f) ? m.diffuse + m.specular : m.diffuse;

  MappedMaterial mm;
  mm.inputs = no_textures();
  mm.inputs.base_color = glm::vec4(base, base_alpha);
  mm.inputs.metallic = metallic;
  mm.inputs.roughness = static_cast<float>(roughness);

  // Emission: emissiveFactor x KHR_materials_emissive_strength (radiance, not a light).
  glm::vec3 emissive(0.0f);
  if (!mat.emissiveFactor.empty()) {
    if (mat.emissiveFactor.size() != 3) fail(label + " emissiveFactor must have 3 numbers");
    for (int i = 0; i < 3; ++i) emissive[i] = static_cast<float>(unit_factor(mat.emissiveFactor[std::size_t(i)]));
  }
  auto strength = mat.extensions.find("KHR_materials_emissive_strength");
  if (strength != mat.extensions.end() && strength->second.IsObject() && strength->second.Has("emissiveStrength")) {
    const tinygltf::Value& v = strength->second.Get("emissiveStrength");
    if (!v.IsNumber() || !(v.GetNumberAsDouble() >= 0.0) || !std::isfinite(v.GetNumberAsDouble()))
      fail(label + " KHR_materials_emissive_strength.emissiveStrength must be a finite number >= 0");
    emissive *= to_float(v.GetNumberAsDouble(), label + " emissiveStrength");
  }
  m.emissive_r = emissive.x;
  m.emissive_g = emissive.y;
  m.emissive_b = emissive.z;
  mm.inputs.emissive = emissive;

  if (mat.alphaMode == "MASK") {
    mm.alpha = MappedMaterial::Alpha::mask;
    if (!std::isfinite(mat.alphaCutoff) || mat.alphaCutoff < 0.0)
      fail(label + " alphaCutoff must be a finite number >= 0");
    mm.inputs.alpha_cutoff = static_cast<float>(mat.alphaCutoff);
  } else if (mat.alphaMode == "BLEND") {
    // Whitted rays have no blending order: BLEND cuts out at 0.5 (docs/materials.md).
    mm.alpha = MappedMaterial::Alpha::blend;
    mm.inputs.alpha_cutoff = 0.5f;
  } else if (mat.alphaMode != "OPAQUE" && !mat.alphaMode.empty()) {
    fail(label + " alphaMode is '" + mat.alphaMode + "' (OPAQUE, MASK or BLEND)");
  }
  mm.double_sided = mat.doubleSided;

  mm.inputs.fixed_fields = apply_raio_extras(mat.extras, label, m, warnings);
  mm.phong = m;

  auto slot = [](const tinygltf::TextureInfo& t) { return TextureSlot{t.index, t.texCoord, transform_of(t.extensions)}; };
  mm.inputs.base_texture = textures.bind(slot(pbr.baseColorTexture), true, label + " baseColorTexture");
  mm.inputs.metallic_roughness_texture =
      textures.bind(slot(pbr.metallicRoughnessTexture), false, label + " metallicRoughnessTexture");
  mm.inputs.normal_texture = textures.bind(
      TextureSlot{mat.normalTexture.index, mat.normalTexture.texCoord, transform_of(mat.normalTexture.extensions)}, false,
      label + " normalTexture");
  mm.inputs.normal_scale = static_cast<float>(std::isfinite(mat.normalTexture.scale) ? mat.normalTexture.scale : 1.0);
  mm.inputs.occlusion_texture = textures.bind(
      TextureSlot{mat.occlusionTexture.index, mat.occlusionTexture.texCoord, transform_of(mat.occlusionTexture.extensions)},
      false, label + " occlusionTexture");
  mm.inputs.occlusion_strength = static_cast<float>(unit_factor(mat.occlusionTexture.strength));
  mm.inputs.emissive_texture = textures.bind(slot(mat.emissiveTexture), true, label + " emissiveTexture");
  const gpu::ShadingMaterial& in = mm.inputs;
  mm.varies = in.base_texture != gpu::RAIO_NO_TEXTURE || in.metallic_roughness_texture != gpu::RAIO_NO_TEXTURE ||
              in.normal_texture != gpu::RAIO_NO_TEXTURE || in.occlusion_texture != gpu::RAIO_NO_TEXTURE ||
              (in.emissive_texture != gpu::RAIO_NO_TEXTURE && (emissive.x > 0 || emissive.y > 0 || emissive.z > 0));
  return mm;
}

}  // namespace raio::gltf
