// The scene as the backends take it: buffers in traversal order, plus the acceleration
// structure the scene was fitted with. Built once per scene, shared by both backends.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "scene.h"
#include "shared/layout.h"

namespace raio {

enum class Accel { auto_select, list, bvh };
enum class IntersectMethod { watertight, mt_epsilon };

struct BvhStats {
  double build_ms = 0.0;
  std::uint32_t nodes = 0;
  std::uint32_t leaves = 0;
  std::uint32_t depth = 0;
  double sah_cost = 0.0;
};

struct PreparedScene {
  std::vector<gpu::Triangle> triangles;  // traversal order; Triangle.id is the load order
  std::vector<gpu::BvhNode> nodes;       // empty when traversing the flat list
  std::vector<gpu::TriangleNormals> normals;  // by Triangle.id; empty if the scene has none
  std::vector<gpu::Material> materials;
  std::vector<gpu::Light> lights;
  bool uses_bvh = false;
  BvhStats bvh;
  std::string accel_reason;  // why auto chose what it chose
  bool has_mirrors = false;
};

// Triangle count at and above which --accel auto builds a BVH; measured, see
// docs/accel-crossover.md.
std::uint32_t accel_crossover_triangles();

PreparedScene prepare_scene(const Scene& scene, Accel accel);

}  // namespace raio
