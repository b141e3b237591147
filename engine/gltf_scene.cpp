// The node walk that defines load order (and so the primid AOV): depth-first over the
// default scene's root nodes, each node's mesh primitives in order, triangles in index order.
// Positions and normals are flattened to world space here.
//
// The hierarchy is checked first (glTF 2.0 section 3.5.3: a node has at most one parent, no
// cycles, scene roots have none), which makes the walk visit each node once: a file whose 40
// nodes each list the next one twice has 2^40 paths, and was walked path by path. The walk
// keeps its own stack, so a chain as long as kMaxNodes cannot overflow the thread's.
#include <array>
#include <cmath>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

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

class Walker {
 public:
  Walker(const tinygltf::Model& model, Scene& scene) : model_(model), scene_(scene) {}

  void run() {
    std::vector<int> roots = root_nodes();
    with_normals_ = any_normals(roots);
    for (std::size_t i = 0; i < model_.materials.size(); ++i) {
      scene_.materials.push_back(map_material(model_.materials[i], int(i), scene_.warnings));
      if (material_uses_textures(model_.materials[i])) ++textured_materials_;
    }
    walk(roots);
    finish();
  }

 private:
  std::vector<int> root_nodes() const {
    const std::vector<int> parent = check_hierarchy(model_);
    if (!model_.scenes.empty()) {
      int s = model_.defaultScene;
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
    if (n.mesh >= 0) {
      if (static_cast<std::size_t>(n.mesh) >= model_.meshes.size())
        fail(label + " names mesh " + std::to_string(n.mesh) + ", which does not exist");
      const tinygltf::Mesh& mesh = model_.meshes[std::size_t(n.mesh)];
      for (std::size_t p = 0; p < mesh.primitives.size(); ++p)
        add_primitive(mesh.primitives[p],
                      "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(p), world);
    }
    return world;
  }

  std::uint32_t material_index(int m, const std::string& label) {
    if (m < 0) {
      if (default_material_ < 0) {
        default_material_ = int(scene_.materials.size());
        scene_.materials.push_back(default_material());
      }
      return std::uint32_t(default_material_);
    }
    if (static_cast<std::size_t>(m) >= model_.materials.size())
      fail(label + " names material " + std::to_string(m) + ", which does not exist");
    return std::uint32_t(m);
  }

  void add_primitive(const tinygltf::Primitive& prim, const std::string& label,
                     const glm::dmat4& world) {
    if (!is_triangle_mode(prim.mode)) {
      if (prim.mode < TINYGLTF_MODE_POINTS || prim.mode > TINYGLTF_MODE_LINE_STRIP)
        fail(label + " has unknown mode " + std::to_string(prim.mode));
      ++skipped_modes_[std::size_t(prim.mode)];
      return;
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
      ++skipped_no_position_;
      return;
    }
    const std::uint32_t material = material_index(prim.material, label);
    const std::vector<glm::vec3> pos = read_vec3_float(model_, pos_it->second, label + " POSITION");
    std::vector<glm::vec3> nrm;
    auto nrm_it = prim.attributes.find("NORMAL");
    if (with_normals_ && nrm_it != prim.attributes.end()) {
      nrm = read_vec3_float(model_, nrm_it->second, label + " NORMAL");
      if (nrm.size() != pos.size())
        fail(label + " has " + std::to_string(nrm.size()) + " normals for " +
             std::to_string(pos.size()) + " positions");
    }
    std::vector<std::uint32_t> idx;
    if (prim.indices >= 0) {
      idx = read_indices(model_, prim.indices);
      for (std::uint32_t i : idx)
        if (i >= pos.size())
          fail(label + " index " + std::to_string(i) + " out of range (" +
               std::to_string(pos.size()) + " vertices)");
    } else {
      idx.resize(pos.size());
      for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint32_t(i);
    }

    // World space once per vertex, in double so deep hierarchies do not lose precision.
    const glm::dmat3 linear(world);
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
    // A mirroring transform reverses the winding; swapping two vertices restores it.
    const bool flip = glm::determinant(linear) < 0.0;
    std::vector<glm::vec3> wpos(pos.size());
    for (std::size_t i = 0; i < pos.size(); ++i)
      wpos[i] = glm::vec3(world * glm::dvec4(glm::dvec3(pos[i]), 1.0));
    std::vector<glm::dvec3> wnrm(nrm.size());
    for (std::size_t i = 0; i < nrm.size(); ++i) wnrm[i] = normal_matrix * glm::dvec3(nrm[i]);

    const std::vector<std::array<std::uint32_t, 3>> tris = triangles_of(prim.mode, idx);
    if (scene_.triangles.size() + tris.size() > kMaxTriangles)
      fail(label + " brings the scene to " + std::to_string(scene_.triangles.size() + tris.size()) +
           " triangles, more than the limit of " + std::to_string(kMaxTriangles) + " (see README \"Limits\")");
    for (auto t : tris) {
      if (flip) std::swap(t[1], t[2]);
      const glm::vec3 &a = wpos[t[0]], &b = wpos[t[1]], &c = wpos[t[2]];
      if (!with_normals_) {
        add_triangle(scene_, a, b, c, material, nullptr);
        continue;
      }
      // Missing or zero normals shade flat: the geometric normal, as without any normals.
      const glm::vec3 face = unit_or(glm::cross(glm::dvec3(b - a), glm::dvec3(c - a)),
                                     glm::vec3(0.0f, 0.0f, 1.0f));
      gpu::TriangleNormals tn{face, face, face};
      if (!nrm.empty()) {
        tn.n0 = unit_or(wnrm[t[0]], face);
        tn.n1 = unit_or(wnrm[t[1]], face);
        tn.n2 = unit_or(wnrm[t[2]], face);
      }
      add_triangle(scene_, a, b, c, material, &tn);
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
    if (textured_materials_ > 0 || !model_.textures.empty())
      scene_.warnings.push_back("textures are not supported: " +
                                std::to_string(model_.textures.size()) +
                                " texture(s) ignored, materials use their factors only");
    // Dropped triangles are reported through Scene's counters, which apps/ print; a warning
    // here would say it twice.
    if (scene_.materials.empty()) scene_.materials.push_back(default_material());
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
  bool with_normals_ = false;
  int default_material_ = -1;
  std::array<std::size_t, 4> skipped_modes_{};
  std::size_t skipped_no_position_ = 0;
  std::size_t textured_materials_ = 0;
};

}  // namespace

void build_scene(const tinygltf::Model& model, Scene& scene) { Walker(model, scene).run(); }

}  // namespace raio::gltf
