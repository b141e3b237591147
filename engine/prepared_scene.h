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
  // Shading inputs (empty for scenes without textures, vertex colours or cut-outs).
  std::vector<gpu::ShadingMaterial> shading_materials;
  std::vector<gpu::TriangleUVs> uvs;           // by Triangle.id
  std::vector<gpu::TriangleColors> colors;     // by Triangle.id
  std::vector<gpu::TriangleTangents> tangents; // by Triangle.id
  TexturePool textures;                        // the scene's textures, then the environment's
  gpu::SkyParams sky{};
  bool has_sky = false;          // misses see a colour or an environment (RAIO_FLAG_SKY)
  bool varying = false;          // some triangle's material varies per hit
  bool hit_filter = false;       // some triangle is alpha-tested or culls its back
  bool emissive = false;         // some material emits
  bool uses_bvh = false;
  BvhStats bvh;
  std::string accel_reason;  // why auto chose what it chose
  bool has_mirrors = false;
};

// Triangle count at and above which --accel auto builds a BVH; measured, see
// docs/accel-crossover.md.
std::uint32_t accel_crossover_triangles();

PreparedScene prepare_scene(const Scene& scene, Accel accel);

// The frame flags the scene's features ask for (RAIO_FLAG_SHADING_INPUTS, ...).
std::uint32_t scene_feature_flags(const PreparedScene& p);

}  // namespace raio
