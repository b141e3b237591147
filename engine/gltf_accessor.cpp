// Reads glTF accessors into plain arrays. tinygltf parses the JSON but checks no offsets, so
// every byte range is checked here before it is read: a bad file must give an error, never a
// read past a buffer.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>

#include "gltf_internal.h"

namespace raio::gltf {

void fail(const std::string& what) { throw Problem(what); }

float to_float(double v, const std::string& label) {
  if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
    std::ostringstream text;
    text << v;
    fail(label + " is " + text.str() + ", which overflows float (largest 3.4e38)");
  }
  return static_cast<float>(v);
}

int to_index(const tinygltf::Value& v, const std::string& label) {
  if (!v.IsNumber()) fail(label + " must be a number");
  const double d = v.GetNumberAsDouble();
  if (!(d >= -1.0 && d < 2147483648.0) || d != std::floor(d)) fail(label + " must be an integer index");
  return static_cast<int>(d);
}

namespace {

// Without backing data an accessor is all zeros; a huge count would only allocate memory.
constexpr std::size_t max_unbacked_count = std::size_t{1} << 26;

std::size_t component_size(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
    case TINYGLTF_COMPONENT_TYPE_INT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
    default: return 0;
  }
}

const char* component_name(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
    default: return "unknown";
  }
}

// count elements of elem bytes, `stride` apart, starting byte_offset into a buffer view.
struct Strided {
  const unsigned char* first = nullptr;
  std::size_t stride = 0;
  std::size_t count = 0;
  const unsigned char* at(std::size_t i) const { return first + i * stride; }
};

// Checks the view against its buffer and the element range against the view. packed: the
// view's byteStride does not apply (sparse index and value arrays are tightly packed).
Strided locate(const tinygltf::Model& model, int view_index, std::size_t byte_offset,
               std::size_t count, std::size_t elem, bool packed, const std::string& label) {
  if (view_index < 0 || static_cast<std::size_t>(view_index) >= model.bufferViews.size())
    fail(label + " names bufferView " + std::to_string(view_index) + ", which does not exist");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(view_index)];
  const std::string vname = "bufferView " + std::to_string(view_index);
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
    fail(vname + " names buffer " + std::to_string(view.buffer) + ", which does not exist");
  const tinygltf::Buffer& buffer = model.buffers[static_cast<std::size_t>(view.buffer)];
  std::size_t view_end = 0;
  if (__builtin_add_overflow(view.byteOffset, view.byteLength, &view_end) ||
      view_end > buffer.data.size())
    fail(vname + " spans bytes " + std::to_string(view.byteOffset) + ".." +
         std::to_string(view.byteOffset + view.byteLength) + " but buffer " +
         std::to_string(view.buffer) + " holds only " + std::to_string(buffer.data.size()) +
         " (buffer too short)");
  std::size_t stride = elem;
  if (!packed && view.byteStride != 0) {
    if (view.byteStride < elem)
      fail(vname + " has byteStride " + std::to_string(view.byteStride) +
           ", smaller than the " + std::to_string(elem) + "-byte elements of " + label);
    stride = view.byteStride;
  }
  std::size_t need = 0;
  if (count > 0) {
    std::size_t span = 0;
    if (__builtin_mul_overflow(stride, count - 1, &span) ||
        __builtin_add_overflow(span, elem, &span) ||
        __builtin_add_overflow(span, byte_offset, &need))
      need = std::numeric_limits<std::size_t>::max();
  }
  if (need > view.byteLength)
    fail(label + " out of range: " + std::to_string(count) + " elements need " +
         (need == std::numeric_limits<std::size_t>::max() ? std::string("more than 2^64")
                                                          : std::to_string(need)) +
         " bytes of " + vname + ", which has " + std::to_string(view.byteLength));
  return {buffer.data.data() + view.byteOffset + byte_offset, stride, count};
}

std::uint32_t read_uint(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return *p;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      std::uint16_t v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
    default: {
      std::uint32_t v;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
  }
}

bool is_index_type(int component_type) {
  return component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
         component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ||
         component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
}

const tinygltf::Accessor& get_accessor(const tinygltf::Model& model, int index,
                                       const std::string& label) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    fail(label + " names accessor " + std::to_string(index) + ", which does not exist");
  return model.accessors[static_cast<std::size_t>(index)];
}

// Reads `elem`-byte elements of an accessor through `decode`, then applies its sparse
// substitution. out must already hold acc.count default (zero) values.
template <class T, class Decode>
void read_elements(const tinygltf::Model& model, const tinygltf::Accessor& acc,
                   std::size_t elem, const std::string& label, std::vector<T>& out,
                   Decode decode) {
  if (acc.bufferView >= 0) {
    Strided s = locate(model, acc.bufferView, acc.byteOffset, acc.count, elem, false, label);
    for (std::size_t i = 0; i < s.count; ++i) out[i] = decode(s.at(i));
  }
  if (!acc.sparse.isSparse) return;
  const std::string slabel = label + " (sparse)";
  if (acc.sparse.count < 0) fail(slabel + " has a negative count");
  const auto n = static_cast<std::size_t>(acc.sparse.count);
  const int itype = acc.sparse.indices.componentType;
  if (!is_index_type(itype))
    fail(slabel + " indices have component type " + component_name(itype) +
         "; glTF allows UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  if (acc.sparse.indices.byteOffset < 0 || acc.sparse.values.byteOffset < 0)
    fail(slabel + " has a negative byteOffset");
  Strided idx = locate(model, acc.sparse.indices.bufferView,
                       static_cast<std::size_t>(acc.sparse.indices.byteOffset), n,
                       component_size(itype), true, slabel + " indices");
  Strided val = locate(model, acc.sparse.values.bufferView,
                       static_cast<std::size_t>(acc.sparse.values.byteOffset), n, elem, true,
                       slabel + " values");
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = read_uint(idx.at(i), itype);
    if (k >= out.size())
      fail(slabel + " index " + std::to_string(k) + " out of range (count " +
           std::to_string(out.size()) + ")");
    out[k] = decode(val.at(i));
  }
}

// Run before allocating acc.count elements, so a lying count fails instead of exhausting memory.
void check_count(const tinygltf::Model& model, const tinygltf::Accessor& acc, std::size_t elem,
                 const std::string& label) {
  if (acc.bufferView >= 0)
    locate(model, acc.bufferView, acc.byteOffset, acc.count, elem, false, label);
  else if (acc.count > max_unbacked_count)
    fail(label + " has count " + std::to_string(acc.count) + " and no bufferView");
}

}  // namespace

std::vector<glm::vec3> read_vec3_float(const tinygltf::Model& model, int index,
                                       const std::string& what) {
  const std::string label = what + " accessor " + std::to_string(index);
  const tinygltf::Accessor& acc = get_accessor(model, index, label);
  // Quantized positions (KHR_mesh_quantization) would need a dequantization step we lack.
  if (acc.type != TINYGLTF_TYPE_VEC3 || acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT ||
      acc.normalized)
    fail(label + " has unsupported component type " + component_name(acc.componentType) +
         (acc.normalized ? " (normalized)" : "") +
         (acc.type != TINYGLTF_TYPE_VEC3 ? " or is not VEC3" : "") +
         "; it must be FLOAT VEC3, not normalized");
  check_count(model, acc, 12, label);
  std::vector<glm::vec3> out(acc.count, glm::vec3(0.0f));
  read_elements(model, acc, 12, label, out, [](const unsigned char* p) {
    glm::vec3 v;
    std::memcpy(&v[0], p, 12);
    return v;
  });
  return out;
}

namespace {

int type_components(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
  }
}

// glTF 2.0 section 3.11: normalized integers map to [0, 1] or [-1, 1] (signed: max(c / M, -1)).
float decode_component(const unsigned char* p, int ctype, bool normalized) {
  switch (ctype) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const auto v = static_cast<std::int8_t>(*p);
      return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v);
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*p) / 255.0f : float(*p);
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v);
    }
    default: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? float(v) / 65535.0f : float(v);
    }
  }
}

}  // namespace

std::vector<glm::vec4> read_attribute(const tinygltf::Model& model, int index, const std::string& what,
                                      int components, bool or_four, bool quantized_ok) {
  const std::string label = what + " accessor " + std::to_string(index);
  const tinygltf::Accessor& acc = get_accessor(model, index, label);
  const int n = type_components(acc.type);
  if (n != components && !(or_four && n == 4))
    fail(label + " has " + (n ? std::to_string(n) + " components" : std::string("an unknown type")) + "; " + what +
         " needs " + std::to_string(components) + (or_four ? " or 4" : ""));
  const int ct = acc.componentType;
  const bool small_int = ct == TINYGLTF_COMPONENT_TYPE_BYTE || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                         ct == TINYGLTF_COMPONENT_TYPE_SHORT || ct == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
  if (ct != TINYGLTF_COMPONENT_TYPE_FLOAT && !(small_int && quantized_ok))
    fail(label + " has component type " + component_name(ct) + (acc.normalized ? " (normalized)" : "") + "; " + what +
         (quantized_ok ? " must be FLOAT, BYTE, UNSIGNED_BYTE, SHORT or UNSIGNED_SHORT"
                       : " must be FLOAT (quantized types need KHR_mesh_quantization)"));
  if (ct == TINYGLTF_COMPONENT_TYPE_FLOAT && acc.normalized) fail(label + " is FLOAT and normalized, which glTF forbids");
  const std::size_t csize = component_size(ct);
  const std::size_t elem = csize * std::size_t(n);
  check_count(model, acc, elem, label);
  std::vector<glm::vec4> out(acc.count, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  const bool norm = acc.normalized;
  read_elements(model, acc, elem, label, out, [&](const unsigned char* p) {
    glm::vec4 v(0.0f, 0.0f, 0.0f, 1.0f);
    for (int c = 0; c < n; ++c) v[c] = decode_component(p + std::size_t(c) * csize, ct, norm);
    return v;
  });
  return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index) {
  const std::string label = "index accessor " + std::to_string(index);
  const tinygltf::Accessor& acc = get_accessor(model, index, label);
  if (acc.type != TINYGLTF_TYPE_SCALAR || !is_index_type(acc.componentType) || acc.normalized)
    fail(label + " has unsupported component type " + component_name(acc.componentType) +
         (acc.type != TINYGLTF_TYPE_SCALAR ? " or is not SCALAR" : "") +
         "; indices must be SCALAR UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
  check_count(model, acc, component_size(acc.componentType), label);
  std::vector<std::uint32_t> out(acc.count, 0u);
  const int ctype = acc.componentType;
  read_elements(model, acc, component_size(ctype), label, out,
                [ctype](const unsigned char* p) { return read_uint(p, ctype); });
  return out;
}

}  // namespace raio::gltf
