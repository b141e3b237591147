// The node walk that defines load order (and so the primid AOV): depth-first over the
// default scene's root nodes, each node's mesh primitives in order, triangles in index order.
// Positions and normals are flattened to world space here.
//
// The hierarchy is checked first (glTF 2.0 section 3.5.3: a node has at most one parent, no
// cycles, scene roots have none), which makes the walk visit each node once: a file whose 40
// nodes each list the next one twice has 2^40 paths, and was walked path by path. The walk
// keeps its own stack, so a chain as long as kMaxNodes cannot overflow the thread's.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <unordered_map>

#include "draco_decode.h"
#include "gltf_internal.h"
#include "gltf_loader.h"

namespace raio::gltf {

namespace {

const char* mode_name(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS: return "POINTS";
    case TINYGLTF_MODE_LINE: return "LINES";
    case TINYGLTF_MODE_LINE_LOOP: return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP: return "LINE_STRIP";
    default: return "?";
  }
}

bool is_triangle_mode(int mode) {
  return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP ||
         mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

glm::dmat4 local_matrix(const tinygltf::Node& node, const std::string& label) {
  if (!node.matrix.empty()) {
    if (node.matrix.size() != 16) fail(label + " matrix must have 16 numbers");
    return glm::make_mat4(node.matrix.data());  // both column-major
  }
  glm::dmat4 m(1.0);
  if (!node.translation.empty()) {
    if (node.translation.size() != 3) fail(label + " translation must have 3 numbers");
    m = glm::translate(m, glm::make_vec3(node.translation.data()));
  }
  if (!node.rotation.empty()) {
    if (node.rotation.size() != 4) fail(label + " rotation must have 4 numbers");
    const auto& r = node.rotation;  // glTF stores x, y, z, w
    m = m * glm::mat4_cast(glm::normalize(glm::dquat(r[3], r[0], r[1], r[2])));
  }
  if (!node.scale.empty()) {
    if (node.scale.size() != 3) fail(label + " scale must have 3 numbers");
    m = glm::scale(m, glm::make_vec3(node.scale.data()));
  }
  return m;
}

// Vertex index triples of a primitive in the order glTF 2.0 section 3.7.2.1 defines.
std::vector<std::array<std::uint32_t, 3>> triangles_of(int mode,
                                                       const std::vector<std::uint32_t>& idx) {
  std::vector<std::array<std::uint32_t, 3>> tris;
  const std::size_t n = idx.size();
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    tris.reserve(n / 3);
    for (std::size_t i = 0; i + 2 < n; i += 3) tris.push_back({idx[i], idx[i + 1], idx[i + 2]});
  } else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
    // Odd triangles swap their last two vertices so all keep the first one's winding.
    for (std::size_t i = 0; i + 2 < n; ++i) {
      const std::size_t odd = i % 2;
      tris.push_back({idx[i], idx[i + 1 + odd], idx[i + 2 - odd]});
    }
  } else {  // TRIANGLE_FAN: {v[i+1], v[i+2], v[0]}
    for (std::size_t i = 0; i + 2 < n; ++i) tris.push_back({idx[i + 1], idx[i + 2], idx[0]});
  }
  return tris;
}

glm::vec3 unit_or(const glm::dvec3& v, const glm::vec3& fallback) {
  const double len = glm::length(v);
  if (!(len > 0.0) || !std::isfinite(len)) return fallback;
  return glm::vec3(v / len);
}

std::string node_name(std::size_t i) { return "node " + std::to_string(i); }

// parent[i]: the one node listing i as a child, or -1. Fails on a second parent, a child
// listed twice, an index out of range and a cycle.
std::vector<int> check_hierarchy(const tinygltf::Model& model) {
  const std::size_t n = model.nodes.size();
  if (n > kMaxNodes)
    fail(std::to_string(n) + " nodes: more than the limit of " + std::to_string(kMaxNodes));
  std::vector<int> parent(n, -1);
  for (std::size_t p = 0; p < n; ++p) {
    for (int c : model.nodes[p].children) {
      if (c < 0 || static_cast<std::size_t>(c) >= n)
        fail(node_name(p) + " names child node " + std::to_string(c) + ", which does not exist");
      const auto ci = static_cast<std::size_t>(c);
      if (ci == p) fail(node_name(p) + " is its own ancestor (cycle in node tree)");
      if (parent[ci] == int(p))
        fail(node_name(ci) + " is listed twice as a child of " + node_name(p) +
             " (glTF allows a node one parent, once)");
      if (parent[ci] >= 0)
        fail(node_name(ci) + " has two parents, " + node_name(std::size_t(parent[ci])) + " and " + node_name(p) +
             " (glTF allows a node one parent)");
      parent[ci] = int(p);
    }
  }
  // With one parent each, a cycle is a parent chain that comes back to where it started.
  std::vector<unsigned char> state(n, 0);  // 0 unseen, 1 on the chain being followed, 2 done
  for (std::size_t start = 0; start < n; ++start) {
    std::size_t i = start;
    while (state[i] == 0 && parent[i] >= 0) {
      state[i] = 1;
      i = std::size_t(parent[i]);
    }
    if (state[i] == 1) fail(node_name(i) + " is its own ancestor (cycle in node tree)");
    for (std::size_t j = start; state[j] == 1; j = std::size_t(parent[j])) state[j] = 2;
    state[i] = 2;
  }
  return parent;
}

// One primitive's vertex data in object space, from accessors or a Draco buffer.
struct PrimitiveData {
  std::vector<glm::vec4> pos, nrm, uv0, uv1, col, tan;
  std::vector<std::uint32_t> idx;  // empty: vertices in order
};

// True when every edge of the primitive (vertices welded by exact position) joins exactly two
// of its triangles: a closed surface, whose back faces no ray from outside can see.
bool is_closed(const std::vector<glm::vec4>& pos, const std::vector<std::array<std::uint32_t, 3>>& tris) {
  std::unordered_map<std::uint64_t, std::uint32_t> weld;
  std::vector<std::uint32_t> id(pos.size());
  auto key = [](const glm::vec4& p) {
    const std::uint64_t x = std::bit_cast<std::uint32_t>(p.x), y = std::bit_cast<std::uint32_t>(p.y),
                        z = std::bit_cast<std::uint32_t>(p.z);
    return x * 0x9E3779B97F4A7C15ull ^ (y * 0xC2B2AE3D27D4EB4Full) ^ (z * 0x165667B19E3779F9ull);
  };
  // Hash collisions would only merge distinct points: count them apart by checking equality.
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> buckets;
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    auto& b = buckets[key(pos[i])];
    std::uint32_t found = UINT32_MAX;
    for (std::uint32_t j : b)
      if (glm::vec3(pos[j]) == glm::vec3(pos[i])) found = id[j];
    if (found == UINT32_MAX) {
      found = next++;
      b.push_back(std::uint32_t(i));
    }
    id[i] = found;
  }
  std::unordered_map<std::uint64_t, int> edges;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      std::uint64_t a = id[t[std::size_t(k)]], b = id[t[std::size_t((k + 1) % 3)]];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      ++edges[a << 32 | b];
    }
  if (edges.empty()) return false;
  for (const auto& [e, n] : edges)
    if (n != 2) return false;
  return true;
}

// Per-vertex tangents from the texture coordinates (tris index pos/nrm/uv), the way MikkTSpace
// builds them: each triangle's dP/du and -dP/dv (glTF's v points down the image), weighted by
// the triangle's angle at the vertex, summed, made orthogonal to the normal; w is the sign of
// the bitangent against cross(N, T). Not MikkTSpace's exact vertex splitting.
std::vector<glm::vec4> generate_tangents(const PrimitiveData& d, const std::vector<glm::vec4>& uv,
                                         const std::vector<std::array<std::uint32_t, 3>>& tris) {
  const std::size_t n = d.pos.size();
  std::vector<glm::dvec3> t(n, glm::dvec3(0.0)), b(n, glm::dvec3(0.0));
  for (const auto& tri : tris) {
    const glm::dvec3 p[3] = {glm::dvec3(d.pos[tri[0]]), glm::dvec3(d.pos[tri[1]]), glm::dvec3(d.pos[tri[2]])};
    const glm::dvec2 w[3] = {glm::dvec2(uv[tri[0]]), glm::dvec2(uv[tri[1]]), glm::dvec2(uv[tri[2]])};
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::dvec2 d1 = w[1] - w[0], d2 = w[2] - w[0];
    const double r = d1.x * d2.y - d2.x * d1.y;
    if (!(std::abs(r) > 1e-20)) continue;
    const glm::dvec3 tu = (e1 * d2.y - e2 * d1.y) / r;
    const glm::dvec3 bv = -(e2 * d1.x - e1 * d2.x) / r;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 a = p[(k + 1) % 3] - p[k], c = p[(k + 2) % 3] - p[k];
      const double la = glm::length(a), lc = glm::length(c);
      if (!(la > 0.0) || !(lc > 0.0)) continue;
      const double angle = std::acos(std::clamp(glm::dot(a, c) / (la * lc), -1.0, 1.0));
      t[tri[std::size_t(k)]] += tu * angle;
      b[tri[std::size_t(k)]] += bv * angle;
    }
  }
  std::vector<glm::vec4> out(n, glm::vec4(0.0f));
  for (std::size_t i = 0; i < n; ++i) {
    glm::dvec3 nn = i < d.nrm.size() ? glm::dvec3(d.nrm[i]) : glm::dvec3(0.0);
    if (glm::dot(nn, nn) > 0.0) {
      nn = glm::normalize(nn);
      t[i] -= nn * glm::dot(nn, t[i]);
    }
    const double len = glm::length(t[i]);
    if (!(len > 1e-20) || !std::isfinite(len)) continue;
    const glm::dvec3 tt = t[i] / len;
    const double w = glm::dot(glm::cross(nn, tt), b[i]) < 0.0 ? -1.0 : 1.0;
    out[i] = glm::vec4(glm::vec3(tt), float(w));
  }
  return out;
}

class Walker {
 public:
  Walker(const tinygltf::Model& model, Scene& scene, const BuildOptions& options)
      : model_(model), scene_(scene), options_(options), textures_(model, scene, options.refused_images, options.textures) {}

  void run() {
    std::vector<int> roots = root_nodes();
    with_normals_ = any_normals(roots);
    for (std::size_t i = 0; i < model_.materials.size(); ++i) {
      mapped_.push_back(map_material(model_.materials[i], int(i), textures_, scene_.warnings));
      scene_.materials.push_back(mapped_.back().phong);
    }
    decide_attributes();
    walk(roots);
    finish();
  }

 private:
  std::vector<int> root_nodes() const {
    const std::vector<int> parent = check_hierarchy(model_);
    if (options_.scene >= 0 && static_cast<std::size_t>(options_.scene) >= model_.scenes.size())
      fail("--scene " + std::to_string(options_.scene) + " does not exist: the file has " +
           std::to_string(model_.scenes.size()) + " scene(s)");
    if (!model_.scenes.empty()) {
      int s = options_.scene >= 0 ? options_.scene : model_.defaultScene;
      if (s < 0) s = 0;
      if (static_cast<std::size_t>(s) >= model_.scenes.size())
        fail("default scene " + std::to_string(s) + " does not exist");
      const std::string scene = "scene " + std::to_string(s);
      const std::vector<int>& roots = model_.scenes[static_cast<std::size_t>(s)].nodes;
      std::vector<bool> listed(model_.nodes.size(), false);
      for (int r : roots) {
        node(r, scene);
        const auto ri = static_cast<std::size_t>(r);
        if (parent[ri] >= 0)
          fail(scene + " lists " + node_name(ri) + " as a root, but " + node_name(std::size_t(parent[ri])) +
               " is its parent (scene nodes must be roots)");
        if (listed[ri]) fail(scene + " lists " + node_name(ri) + " twice");
        listed[ri] = true;
      }
      return roots;
    }
    // No scenes at all: glTF leaves this to the viewer; show every node nobody parents.
    std::vector<int> roots;
    for (std::size_t i = 0; i < parent.size(); ++i)
      if (parent[i] < 0) roots.push_back(int(i));
    return roots;
  }

  const tinygltf::Node& node(int index, const std::string& referrer) const {
    if (index < 0 || static_cast<std::size_t>(index) >= model_.nodes.size())
      fail(referrer + " names node " + std::to_string(index) + ", which does not exist");
    return model_.nodes[static_cast<std::size_t>(index)];
  }

  // Decided before the walk, so scene.normals is all-or-nothing (see docs/materials.md).
  bool any_normals(const std::vector<int>& roots) const {
    std::vector<int> stack = roots;
    std::vector<bool> seen(model_.nodes.size(), false);
    while (!stack.empty()) {
      int i = stack.back();
      stack.pop_back();
      if (i < 0 || static_cast<std::size_t>(i) >= seen.size() || seen[std::size_t(i)]) continue;
      seen[std::size_t(i)] = true;
      const tinygltf::Node& n = model_.nodes[std::size_t(i)];
      if (n.mesh >= 0 && static_cast<std::size_t>(n.mesh) < model_.meshes.size())
        for (const auto& p : model_.meshes[std::size_t(n.mesh)].primitives)
          if (is_triangle_mode(p.mode) && p.attributes.count("NORMAL")) return true;
      stack.insert(stack.end(), n.children.begin(), n.children.end());
    }
    return false;
  }

  // Which per-triangle shading buffers the scene needs (each all or nothing, like normals).
  void decide_attributes() {
    for (const auto& mm : mapped_) {
      with_inputs_ |= mm.varies || mm.alpha != MappedMaterial::Alpha::opaque;
      with_tangents_ |= mm.inputs.normal_texture != gpu::RAIO_NO_TEXTURE;
    }
    for (const auto& mesh : model_.meshes)
      for (const auto& p : mesh.primitives)
        if (p.attributes.count("COLOR_0")) with_colors_ = true;
    with_inputs_ |= with_colors_;
  }

  // Depth-first, children in order, on an explicit stack (check_hierarchy made it a forest).
  void walk(const std::vector<int>& roots) {
    struct Pending {
      int index;
      glm::dmat4 parent;
    };
    std::vector<Pending> stack;
    for (auto r = roots.rbegin(); r != roots.rend(); ++r) stack.push_back({*r, glm::dmat4(1.0)});
    while (!stack.empty()) {
      const Pending top = stack.back();
      stack.pop_back();
      const glm::dmat4 world = visit(top.index, top.parent);
      const std::vector<int>& children = model_.nodes[std::size_t(top.index)].children;
      for (auto c = children.rbegin(); c != children.rend(); ++c) stack.push_back({*c, world});
    }
  }

  // EXT_mesh_gpu_instancing: one matrix per instance, world * T * R * S.
  std::vector<glm::dmat4> instances(const tinygltf::Node& n, const std::string& label, const glm::dmat4& world) {
    auto ext = n.extensions.find("EXT_mesh_gpu_instancing");
    if (ext == n.extensions.end() || !ext->second.IsObject() || !ext->second.Has("attributes")) return {world};
    const tinygltf::Value& attrs = ext->second.Get("attributes");
    std::vector<glm::vec4> t, r, s;
    auto get = [&](const char* key, int comps, std::vector<glm::vec4>& out) {
      if (!attrs.Has(key)) return;
      const tinygltf::Value& v = attrs.Get(key);
      if (!v.IsNumber()) fail(label + " EXT_mesh_gpu_instancing " + key + " must be an accessor index");
      out = read_attribute(model_, to_index(v, label + " EXT_mesh_gpu_instancing " + key), label + " instance " + key,
                           comps, false, true);
    };
    get("TRANSLATION", 3, t);
    get("ROTATION", 4, r);
    get("SCALE", 3, s);
    std::size_t count = std::max({t.size(), r.size(), s.size()});
    if ((!t.empty() && t.size() != count) || (!r.empty() && r.size() != count) || (!s.empty() && s.size() != count))
      fail(label + " EXT_mesh_gpu_instancing attributes have different counts");
    std::vector<glm::dmat4> out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i) {
      glm::dmat4 m(1.0);
      if (!t.empty()) m = glm::translate(m, glm::dvec3(glm::vec3(t[i])));
      if (!r.empty()) m = m * glm::mat4_cast(glm::normalize(glm::dquat(r[i].w, r[i].x, r[i].y, r[i].z)));
      if (!s.empty()) m = glm::scale(m, glm::dvec3(glm::vec3(s[i])));
      out.push_back(world * m);
    }
    ++instanced_nodes_;
    instance_count_ += count;
    return out;
  }

  // The node's own content; returns its world matrix for its children.
  glm::dmat4 visit(int index, const glm::dmat4& parent) {
    const std::string label = "node " + std::to_string(index);
    const tinygltf::Node& n = model_.nodes[std::size_t(index)];
    const glm::dmat4 world = parent * local_matrix(n, label);

    if (n.camera >= 0) {
      if (static_cast<std::size_t>(n.camera) >= model_.cameras.size())
        fail(label + " names camera " + std::to_string(n.camera) + ", which does not exist");
      scene_.cameras.push_back(map_camera(model_.cameras[std::size_t(n.camera)], n.camera, world));
    }
    auto ext = n.extensions.find("KHR_lights_punctual");
    if (ext != n.extensions.end() && ext->second.IsObject() && ext->second.Has("light")) {
      const tinygltf::Value& li = ext->second.Get("light");
      const int l = li.IsNumber() ? li.GetNumberAsInt() : -1;
      if (l < 0 || static_cast<std::size_t>(l) >= model_.lights.size())
        fail(label + " names light " + std::to_string(l) + ", which does not exist");
      scene_.lights.push_back(map_light(model_.lights[std::size_t(l)], l, world));
    }
    if (n.skin >= 0) ++skinned_nodes_;
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= model_.meshes.size())
        fail(label + " names mesh " + std::to_string(n.mesh) + ", which does not exist");
      const tinygltf::Mesh& mesh = model_.meshes[std::size_t(n.mesh)];
      const std::vector<glm::dmat4> worlds = instances(n, label, world);
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
        add_primitive(mesh.primitives[p], "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(p), worlds);
    }
    return world;
  }

  std::uint32_t material_index(int m, const std::string& label) {
    if (m < 0) {
      if (default_material_ < 0) {
        default_material_ = int(scene_.materials.size());
        scene_.materials.push_back(default_material());
        mapped_.push_back(default_mapped_material());
      }
      return std::uint32_t(default_material_);
    }
    if (static_cast<std::size_t>(m) >= model_.materials.size())
      fail(label + " names material " + std::to_string(m) + ", which does not exist");
    return std::uint32_t(m);
  }

  std::span<const unsigned char> view_bytes(int view_index, const std::string& label) const {
    if (view_index < 0 || std::size_t(view_index) >= model_.bufferViews.size())
      fail(label + " names bufferView " + std::to_string(view_index) + ", which does not exist");
    const tinygltf::BufferView& view = model_.bufferViews[std::size_t(view_index)];
    if (view.buffer < 0 || std::size_t(view.buffer) >= model_.buffers.size())
      fail("bufferView " + std::to_string(view_index) + " names buffer " + std::to_string(view.buffer) +
           ", which does not exist");
    const tinygltf::Buffer& buf = model_.buffers[std::size_t(view.buffer)];
    std::size_t end = 0;
    if (__builtin_add_overflow(view.byteOffset, view.byteLength, &end) || end > buf.data.size())
      fail(label + ": bufferView " + std::to_string(view_index) + " runs past the end of buffer " +
           std::to_string(view.buffer));
    return {buf.data.data() + view.byteOffset, view.byteLength};
  }

  PrimitiveData read_primitive(const tinygltf::Primitive& prim, const std::string& label) {
    PrimitiveData d;
    const bool q = options_.quantized;
    auto draco = prim.extensions.find("KHR_draco_mesh_compression");
    if (draco != prim.extensions.end()) {
      const tinygltf::Value& e = draco->second;
      if (!e.IsObject() || !e.Has("bufferView") || !e.Get("bufferView").IsNumber() || !e.Has("attributes") ||
          !e.Get("attributes").IsObject())
        fail(label + " KHR_draco_mesh_compression needs a bufferView and attributes");
      std::map<std::string, int> ids;
      const tinygltf::Value& attrs = e.Get("attributes");
      for (const std::string& k : attrs.Keys())
        if (k == "POSITION" || k == "NORMAL" || k == "TEXCOORD_0" || k == "TEXCOORD_1" || k == "COLOR_0" || k == "TANGENT") {
          if (!attrs.Get(k).IsNumber()) fail(label + " KHR_draco_mesh_compression attribute " + k + " must be a number");
          ids[k] = to_index(attrs.Get(k), label + " KHR_draco_mesh_compression attribute " + k);
        }
      if (!ids.count("POSITION")) fail(label + " KHR_draco_mesh_compression has no POSITION");
      DracoMesh m;
      try {
        m = decode_draco(view_bytes(to_index(e.Get("bufferView"), label + " Draco bufferView"), label + " Draco"), ids);
      } catch (const std::runtime_error& err) {
        fail(label + ": " + err.what());
      }
      for (std::uint32_t i : m.indices)
        if (i >= m.attributes["POSITION"].size()) fail(label + " Draco index out of range");
      d.pos = std::move(m.attributes["POSITION"]);
      d.idx = std::move(m.indices);
      if (m.attributes.count("NORMAL")) d.nrm = std::move(m.attributes["NORMAL"]);
      if (m.attributes.count("TEXCOORD_0")) d.uv0 = std::move(m.attributes["TEXCOORD_0"]);
      if (m.attributes.count("TEXCOORD_1")) d.uv1 = std::move(m.attributes["TEXCOORD_1"]);
      if (m.attributes.count("COLOR_0")) d.col = std::move(m.attributes["COLOR_0"]);
      if (m.attributes.count("TANGENT")) d.tan = std::move(m.attributes["TANGENT"]);
      ++draco_primitives_;
      return d;
    }
    d.pos = read_attribute(model_, prim.attributes.at("POSITION"), label + " POSITION", 3, false, q);
    auto read_opt = [&](const char* name, int comps, bool four, bool quantized, std::vector<glm::vec4>& out) {
      auto it = prim.attributes.find(name);
      if (it == prim.attributes.end()) return;
      out = read_attribute(model_, it->second, label + " " + name, comps, four, quantized);
      if (out.size() != d.pos.size())
        fail(label + " has " + std::to_string(out.size()) + " " + name + " values for " + std::to_string(d.pos.size()) +
             " positions");
    };
    if (with_normals_) read_opt("NORMAL", 3, false, q, d.nrm);
    if (with_inputs_) {
      // Core glTF already allows normalized integer texture coordinates and colours.
      read_opt("TEXCOORD_0", 2, false, true, d.uv0);
      read_opt("TEXCOORD_1", 2, false, true, d.uv1);
      read_opt("COLOR_0", 3, true, true, d.col);
    }
    if (with_tangents_) read_opt("TANGENT", 4, false, q, d.tan);
    if (prim.indices >= 0) {
      d.idx = read_indices(model_, prim.indices);
      for (std::uint32_t i : d.idx)
        if (i >= d.pos.size())
          fail(label + " index " + std::to_string(i) + " out of range (" + std::to_string(d.pos.size()) + " vertices)");
    }
    return d;
  }

  void add_primitive(const tinygltf::Primitive& prim, const std::string& label, const std::vector<glm::dmat4>& worlds) {
    if (!is_triangle_mode(prim.mode)) {
      if (prim.mode < TINYGLTF_MODE_POINTS || prim.mode > TINYGLTF_MODE_LINE_STRIP)
        fail(label + " has unknown mode " + std::to_string(prim.mode));
      ++skipped_modes_[std::size_t(prim.mode)];
      return;
    }
    if (prim.attributes.find("POSITION") == prim.attributes.end()) {
      ++skipped_no_position_;
      return;
    }
    if (!prim.targets.empty()) ++morphed_primitives_;
    const std::uint32_t material = material_index(prim.material, label);
    const MappedMaterial& mm = mapped_[material];
    PrimitiveData d = read_primitive(prim, label);
    std::vector<std::uint32_t> idx = std::move(d.idx);
    if (idx.empty()) {
      idx.resize(d.pos.size());
      for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
    }
    const std::vector<std::array<std::uint32_t, 3>> tris = triangles_of(prim.mode, idx);
    if (scene_.triangles.size() + tris.size() * worlds.size() > options_.max_triangles)
      fail(label + " brings the scene to " + std::to_string(scene_.triangles.size() + tris.size() * worlds.size()) +
           " triangles, more than the limit of " + std::to_string(options_.max_triangles) + " (see README \"Limits\")");

    // What varies over this primitive's triangles, and how rays treat them.
    const bool colored = !d.col.empty();
    const bool textured_alpha = mm.inputs.base_texture != gpu::RAIO_NO_TEXTURE || colored;
    std::uint32_t flags = 0;
    if (mm.varies || colored) flags |= gpu::RAIO_TRI_VARYING;
    if (mm.alpha != MappedMaterial::Alpha::opaque) {
      if (textured_alpha)
        flags |= gpu::RAIO_TRI_ALPHA_MASK;
      else if (mm.inputs.base_color.w < mm.inputs.alpha_cutoff)
        return;  // cut out everywhere
    }
    if (!mm.double_sided && !is_closed(d.pos, tris)) flags |= gpu::RAIO_TRI_CULL_BACK;
    if (with_tangents_ && d.tan.empty() && mm.inputs.normal_texture != gpu::RAIO_NO_TEXTURE) {
      const std::uint32_t set = scene_.textures.refs[mm.inputs.normal_texture].texcoord;
      const std::vector<glm::vec4>& uv = set == 1 ? d.uv1 : d.uv0;
      if (uv.size() == d.pos.size()) {
        d.tan = generate_tangents(d, uv, tris);
        ++generated_tangents_;
      }
    }

    for (const glm::dmat4& world : worlds) {
      // World space once per vertex, in double so deep hierarchies do not lose precision.
      const glm::dmat3 linear(world);
      const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
      // A mirroring transform reverses the winding; swapping two vertices restores it.
      const bool flip = glm::determinant(linear) < 0.0;
      std::vector<glm::vec3> wpos(d.pos.size());
      for (std::size_t i = 0; i < d.pos.size(); ++i) wpos[i] = glm::vec3(world * glm::dvec4(glm::dvec3(glm::vec3(d.pos[i])), 1.0));
      std::vector<glm::dvec3> wnrm(d.nrm.size());
      for (std::size_t i = 0; i < d.nrm.size(); ++i) wnrm[i] = normal_matrix * glm::dvec3(glm::vec3(d.nrm[i]));
      std::vector<glm::vec4> wtan(d.tan.size());
      for (std::size_t i = 0; i < d.tan.size(); ++i) {
        const glm::vec3 t = unit_or(linear * glm::dvec3(glm::vec3(d.tan[i])), glm::vec3(0.0f));
        wtan[i] = glm::vec4(t, (d.tan[i].w < 0.0f) != flip ? -1.0f : 1.0f);
      }
      for (auto t : tris) {
        if (flip) std::swap(t[1], t[2]);
        const glm::vec3 &a = wpos[t[0]], &b = wpos[t[1]], &c = wpos[t[2]];
        const std::size_t before = scene_.triangles.size();
        if (!with_normals_) {
          add_triangle(scene_, a, b, c, material, nullptr);
        } else {
          // Missing or zero normals shade flat: the geometric normal, as without any normals.
          const glm::vec3 face = unit_or(glm::cross(glm::dvec3(b - a), glm::dvec3(c - a)), glm::vec3(0.0f, 0.0f, 1.0f));
          gpu::TriangleNormals tn{face, face, face};
          if (!d.nrm.empty()) {
            tn.n0 = unit_or(wnrm[t[0]], face);
            tn.n1 = unit_or(wnrm[t[1]], face);
            tn.n2 = unit_or(wnrm[t[2]], face);
          }
          add_triangle(scene_, a, b, c, material, &tn);
        }
        if (scene_.triangles.size() == before) continue;  // dropped (degenerate, non-finite)
        scene_.triangles.back().flags = flags;
        if (with_inputs_) {
          gpu::TriangleUVs u{};
          glm::vec4* out[3] = {&u.uv0, &u.uv1, &u.uv2};
          for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = t[std::size_t(k)];
            const glm::vec2 s0 = v < d.uv0.size() ? glm::vec2(d.uv0[v]) : glm::vec2(0.0f);
            const glm::vec2 s1 = v < d.uv1.size() ? glm::vec2(d.uv1[v]) : glm::vec2(0.0f);
            *out[k] = glm::vec4(s0, s1);
          }
          scene_.uvs.push_back(u);
        }
        if (with_colors_) {
          gpu::TriangleColors col{glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f)};
          if (colored) {
            col.c0 = d.col[t[0]];
            col.c1 = d.col[t[1]];
            col.c2 = d.col[t[2]];
          }
          scene_.colors.push_back(col);
        }
        if (with_tangents_) {
          gpu::TriangleTangents tt{glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f)};
          if (!wtan.empty()) {
            tt.t0 = wtan[t[0]];
            tt.t1 = wtan[t[1]];
            tt.t2 = wtan[t[2]];
          }
          scene_.tangents.push_back(tt);
        }
      }
    }
  }

  void finish() {
    for (int mode = TINYGLTF_MODE_POINTS; mode <= TINYGLTF_MODE_LINE_STRIP; ++mode)
      if (skipped_modes_[std::size_t(mode)] > 0)
        scene_.warnings.push_back("skipped " + std::to_string(skipped_modes_[std::size_t(mode)]) +
                                  " primitive(s) of mode " + mode_name(mode) +
                                  ": only triangles are rendered");
    if (skipped_no_position_ > 0)
      scene_.warnings.push_back("skipped " + std::to_string(skipped_no_position_) +
                                " primitive(s) without POSITION");
    if (skinned_nodes_ > 0)
      scene_.warnings.push_back(std::to_string(model_.skins.size()) + " skin(s) on " + std::to_string(skinned_nodes_) +
                                " node(s): skinning is not supported, meshes render in their bind pose");
    if (morphed_primitives_ > 0)
      scene_.warnings.push_back(std::to_string(morphed_primitives_) +
                                " primitive(s) with morph targets: not supported, the base mesh is rendered");
    if (!model_.animations.empty())
      scene_.warnings.push_back(std::to_string(model_.animations.size()) +
                                " animation(s): not supported, the scene renders as its nodes stand");
    if (scene_.materials.empty()) {
      scene_.materials.push_back(default_material());
      mapped_.push_back(default_mapped_material());
    }
    if (with_inputs_)
      for (const MappedMaterial& mm : mapped_) scene_.shading_materials.push_back(mm.inputs);
    // Dropped triangles are reported through Scene's counters, which apps/ print; a warning
    // here would say it twice.
    // Triangles that were all dropped still make a scene: its picture is the background, as in
    // other renderers. A file with no triangles at all is more likely the wrong file.
    const std::size_t dropped = scene_.dropped_degenerate + scene_.dropped_nonfinite;
    if (scene_.triangles.empty() && dropped == 0) fail("no triangles in the scene");
    if (scene_.triangles.empty())
      scene_.warnings.push_back("all " + std::to_string(dropped) +
                                " triangles are zero-area or non-finite: the image shows only the background");
  }

  const tinygltf::Model& model_;
  Scene& scene_;
  BuildOptions options_;
  TextureBinder textures_;
  std::vector<MappedMaterial> mapped_;
  bool with_normals_ = false;
  bool with_inputs_ = false, with_colors_ = false, with_tangents_ = false;
  int default_material_ = -1;
  std::array<std::size_t, 4> skipped_modes_{};
  std::size_t skipped_no_position_ = 0;
  std::size_t skinned_nodes_ = 0, morphed_primitives_ = 0, draco_primitives_ = 0, generated_tangents_ = 0;
  std::size_t instanced_nodes_ = 0, instance_count_ = 0;
};

}  // namespace

void build_scene(const tinygltf::Model& model, Scene& scene, const BuildOptions& options) {
  Walker(model, scene, options).run();
}

}  // namespace raio::gltf
