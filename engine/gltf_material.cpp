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
void apply_raio_extras(const tinygltf::Value& extras, const std::string& label,
                       gpu::Material& m, std::vector<std::string>& warnings) {
  if (!extras.IsObject() || !extras.Has("raio")) return;
  const tinygltf::Value& r = extras.Get("raio");
  const std::string rl = label + " extras.raio";
  if (!r.IsObject()) fail(rl + " must be an object");
  for (const std::string& key : r.Keys()) {
    const tinygltf::Value& v = r.Get(key);
    const std::string kl = rl + "." + key;
    if (key == "ambient") {
      m.ambient = read_rgb(v, kl);
    } else if (key == "diffuse") {
      m.diffuse = read_rgb(v, kl);
    } else if (key == "specular") {
      m.specular = read_rgb(v, kl);
    } else if (key == "mirror") {
      m.mirror = read_rgb(v, kl);
    } else if (key == "shininess") {
      if (!v.IsNumber() || !(v.GetNumberAsDouble() >= 0.0) ||
          !std::isfinite(v.GetNumberAsDouble()))
        fail(kl + " must be a finite number >= 0");
      m.shininess = to_float(v.GetNumberAsDouble(), kl);
    } else {
      warnings.push_back(kl + " is not a known field (ambient, diffuse, specular, shininess, "
                         "mirror); ignored");
    }
  }
}

}  // namespace

bool material_uses_textures(const tinygltf::Material& mat) {
  return mat.pbrMetallicRoughness.baseColorTexture.index >= 0 ||
         mat.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0 ||
         mat.normalTexture.index >= 0 || mat.occlusionTexture.index >= 0 ||
         mat.emissiveTexture.index >= 0;
}

gpu::Material map_material(const tinygltf::Material& mat, int index,
                           std::vector<std::string>& warnings) {
  const std::string label =
      "material " + std::to_string(index) + (mat.name.empty() ? "" : " '" + mat.name + "'");
  const auto& pbr = mat.pbrMetallicRoughness;
  glm::vec3 base(1.0f);
  if (!pbr.baseColorFactor.empty()) {
    if (pbr.baseColorFactor.size() != 4) fail(label + " baseColorFactor must have 4 numbers");
    for (int i = 0; i < 3; ++i)
      base[i] = static_cast<float>(unit_factor(pbr.baseColorFactor[static_cast<std::size_t>(i)]));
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
  m.ambient = m.diffuse;
  apply_raio_extras(mat.extras, label, m, warnings);
  return m;
}

}  // namespace raio::gltf
