// glTF images, samplers and textures to the scene's texture pool. Images are decoded from the
// bytes tinygltf hands over (data URIs, files granted by gltf_uri.cpp) or from their buffer
// view, checked here against its buffer; an image that is missing, refused or undecodable is
// one warning naming it, and the materials using it keep their factors alone.
#include <array>
#include <cmath>
#include <span>

#include "gltf_internal.h"
#include "texture_decode.h"
#include "texture_pool.h"

namespace raio::gltf {

namespace {

constexpr int kNearest = 9728, kLinear = 9729;
constexpr int kNearestMipNearest = 9984, kLinearMipNearest = 9985, kNearestMipLinear = 9986, kLinearMipLinear = 9987;
constexpr int kClamp = 33071, kMirror = 33648, kRepeat = 10497;

std::uint32_t wrap_bits(int mode, const std::string& label) {
  switch (mode) {
    case kRepeat:
    case -1: return gpu::RAIO_WRAP_REPEAT;
    case kClamp: return gpu::RAIO_WRAP_CLAMP;
    case kMirror: return gpu::RAIO_WRAP_MIRROR;
    default:
      fail(label + " is " + std::to_string(mode) + ", not a glTF wrap mode (33071 CLAMP_TO_EDGE, 33648 "
           "MIRRORED_REPEAT, 10497 REPEAT)");
  }
}

}  // namespace

// Marks the bytes tinygltf read for an image (a data URI or a granted file) as still encoded;
// decode_images reads a buffer-view image from its view itself, after checking the range.
bool keep_encoded_image(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                        const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) return true;
  if (bytes && size > 0) image->image.assign(bytes, bytes + size);
  image->width = -1;  // "encoded": tinygltf sets width/height only for images it decodes
  return true;
}

TextureBinder::TextureBinder(const tinygltf::Model& model, Scene& scene, const std::map<int, std::string>& refused,
                             bool enabled)
    : model_(model), scene_(scene), refused_(refused), enabled_(enabled) {
  images_.resize(model.images.size());
}

std::string TextureBinder::image_label(int i) const {
  const tinygltf::Image& img = model_.images[std::size_t(i)];
  std::string l = "image " + std::to_string(i);
  if (!img.name.empty()) l += " '" + img.name + "'";
  else if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0) l += " '" + img.uri + "'";
  return l;
}

const Rgba8Image* TextureBinder::image(int i) {
  Decoded& d = images_[std::size_t(i)];
  if (d.tried) return d.ok ? &d.image : nullptr;
  d.tried = true;
  const tinygltf::Image& img = model_.images[std::size_t(i)];
  std::span<const unsigned char> bytes;
  if (img.bufferView >= 0) {
    if (std::size_t(img.bufferView) >= model_.bufferViews.size())
      fail(image_label(i) + " names bufferView " + std::to_string(img.bufferView) + ", which does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[std::size_t(img.bufferView)];
    if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size())
      fail("bufferView " + std::to_string(img.bufferView) + " names buffer " + std::to_string(view.buffer) +
           ", which does not exist");
    const tinygltf::Buffer& buf = model_.buffers[std::size_t(view.buffer)];
    std::size_t end = 0;
    if (__builtin_add_overflow(view.byteOffset, view.byteLength, &end) || end > buf.data.size())
      fail(image_label(i) + ": bufferView " + std::to_string(img.bufferView) + " runs past the end of buffer " +
           std::to_string(view.buffer));
    bytes = std::span<const unsigned char>(buf.data.data() + view.byteOffset, view.byteLength);
  } else if (img.width == -1 && !img.image.empty()) {
    bytes = img.image;
  } else {
    auto r = refused_.find(i);
    scene_.warnings.push_back((r != refused_.end() ? r->second : image_label(i) + " could not be read") +
                              ": materials using it keep their factors alone");
    return nullptr;
  }
  std::string why;
  if (!decode_texture_image(bytes, d.image, why)) {
    warn_image(i, why);
    return nullptr;
  }
  d.ok = true;
  return &d.image;
}

void TextureBinder::warn_image(int i, const std::string& why) {
  scene_.warnings.push_back(image_label(i) + " " + why + ": materials using it keep their factors alone");
}

std::uint32_t TextureBinder::bind(const TextureSlot& slot, bool srgb, const std::string& label) {
  if (slot.index < 0 || !enabled_) return gpu::RAIO_NO_TEXTURE;
  if (std::size_t(slot.index) >= model_.textures.size())
    fail(label + " names texture " + std::to_string(slot.index) + ", which does not exist");
  const tinygltf::Texture& tex = model_.textures[std::size_t(slot.index)];
  const std::string tlabel = "texture " + std::to_string(slot.index);
  int source = tex.source;
  if (source < 0) {
    const bool basisu = tex.extensions.count("KHR_texture_basisu") > 0;
    const std::string w = tlabel + (basisu ? " is KTX2 (KHR_texture_basisu), which is not supported"
                                           : " has no image source (or only one in an unsupported extension)");
    if (warned_textures_.insert(slot.index).second) scene_.warnings.push_back(w + ": " + label + " keeps its factor");
    return gpu::RAIO_NO_TEXTURE;
  }
  if (std::size_t(source) >= model_.images.size())
    fail(tlabel + " names image " + std::to_string(source) + ", which does not exist");

  // Sampler: glTF leaves unset filters to the implementation; Raio uses LINEAR and trilinear.
  int mag = -1, min = -1, wrap_s = -1, wrap_t = -1;
  if (tex.sampler >= 0) {
    if (std::size_t(tex.sampler) >= model_.samplers.size())
      fail(tlabel + " names sampler " + std::to_string(tex.sampler) + ", which does not exist");
    const tinygltf::Sampler& s = model_.samplers[std::size_t(tex.sampler)];
    mag = s.magFilter;
    min = s.minFilter;
    wrap_s = s.wrapS;
    wrap_t = s.wrapT;
  }
  const std::string slabel = "sampler " + std::to_string(tex.sampler);
  std::uint32_t bits = wrap_bits(wrap_s, slabel + " wrapS") | wrap_bits(wrap_t, slabel + " wrapT") << gpu::RAIO_SAMPLER_WRAP_T_SHIFT;
  if (mag == kLinear || mag == -1) bits |= gpu::RAIO_SAMPLER_MAG_LINEAR;
  else if (mag != kNearest)
    fail(slabel + " magFilter is " + std::to_string(mag) + ", not a glTF filter (9728 NEAREST, 9729 LINEAR)");
  switch (min) {
    case -1:
    case kLinearMipLinear: bits |= gpu::RAIO_SAMPLER_MIN_LINEAR | gpu::RAIO_SAMPLER_MIP_LINEAR; break;
    case kNearest: break;
    case kLinear: bits |= gpu::RAIO_SAMPLER_MIN_LINEAR; break;
    case kNearestMipNearest: bits |= gpu::RAIO_SAMPLER_MIP_NEAREST; break;
    case kLinearMipNearest: bits |= gpu::RAIO_SAMPLER_MIN_LINEAR | gpu::RAIO_SAMPLER_MIP_NEAREST; break;
    case kNearestMipLinear: bits |= gpu::RAIO_SAMPLER_MIP_LINEAR; break;
    default:
      fail(slabel + " minFilter is " + std::to_string(min) + ", not a glTF filter (9728, 9729, 9984-9987)");
  }
  if (srgb) bits |= gpu::RAIO_SAMPLER_SRGB;
  const bool mips = (bits & (gpu::RAIO_SAMPLER_MIP_LINEAR | gpu::RAIO_SAMPLER_MIP_NEAREST)) != 0;

  // KHR_texture_transform: uv' = T(offset) R S(scale) uv, R turning the UVs by `rotation`
  // counter-clockwise in uv space as the extension says (v points down the image, so the
  // image turns clockwise). TextureTransformTest's markers check the sign.
  int texcoord = slot.texcoord;
  glm::vec3 row0(1, 0, 0), row1(0, 1, 0);
  if (slot.transform && slot.transform->IsObject()) {
    const tinygltf::Value& t = *slot.transform;
    auto num = [&](const tinygltf::Value& v, const std::string& what) {
      if (!v.IsNumber() || !std::isfinite(v.GetNumberAsDouble())) fail(label + " KHR_texture_transform " + what + " must be a finite number");
      return v.GetNumberAsDouble();
    };
    auto pair = [&](const char* key, double dx, double dy) -> std::array<double, 2> {
      if (!t.Has(key)) return {dx, dy};
      const tinygltf::Value& v = t.Get(key);
      if (!v.IsArray() || v.ArrayLen() != 2) fail(label + " KHR_texture_transform " + key + " must be 2 numbers");
      return {num(v.Get(0), key), num(v.Get(1), key)};
    };
    const auto off = pair("offset", 0.0, 0.0);
    const auto sc = pair("scale", 1.0, 1.0);
    const double rot = t.Has("rotation") ? num(t.Get("rotation"), "rotation") : 0.0;
    if (t.Has("texCoord")) texcoord = to_index(t.Get("texCoord"), label + " KHR_texture_transform texCoord");
    const double c = std::cos(rot), s = std::sin(rot);
    row0 = glm::vec3(float(c * sc[0]), float(s * sc[1]), float(off[0]));
    row1 = glm::vec3(float(-s * sc[0]), float(c * sc[1]), float(off[1]));
  }
  if (texcoord < 0 || texcoord > 1) {
    scene_.warnings.push_back(label + " uses TEXCOORD_" + std::to_string(texcoord) +
                              "; only TEXCOORD_0 and TEXCOORD_1 are read, so it keeps its factor");
    return gpu::RAIO_NO_TEXTURE;
  }
  const Rgba8Image* img = image(source);
  if (!img) return gpu::RAIO_NO_TEXTURE;
  const auto key = std::make_tuple(source, srgb, mips);
  auto it = pooled_.find(key);
  if (it == pooled_.end()) {
    PooledImage pi;
    if (!add_image(scene_.textures, *img, srgb, mips, pi)) {
      scene_.warnings.push_back(image_label(source) + " does not fit the texture pool's limit of " +
                                std::to_string(kMaxPoolWords * 4) + " bytes: materials using it keep their factors");
      return gpu::RAIO_NO_TEXTURE;
    }
    it = pooled_.emplace(key, pi).first;
  }
  uses_texcoord1_ |= texcoord == 1;
  scene_.textures.refs.push_back(make_texture_ref(it->second, bits, std::uint32_t(texcoord), row0, row1));
  return std::uint32_t(scene_.textures.refs.size() - 1);
}

}  // namespace raio::gltf
