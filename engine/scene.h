// The scene as the renderer keeps it: only what the kernels read (positions, optional vertex
// normals, materials, lights) plus the cameras and bounds the host needs to frame it.
#pragma once
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "shared/layout.h"

namespace raio {

struct Bounds {
  glm::vec3 lo{std::numeric_limits<float>::infinity()};
  glm::vec3 hi{-std::numeric_limits<float>::infinity()};
  void extend(const glm::vec3& p) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  bool valid() const { return lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z; }
  glm::vec3 center() const { return 0.5f * (lo + hi); }
  float radius() const { return valid() ? 0.5f * glm::length(hi - lo) : 0.0f; }
};

struct CameraDesc {
  enum class Projection { perspective, orthographic };
  Projection projection = Projection::perspective;
  glm::mat4 to_world{1.0f};  // camera looks down its local -Z, +Y up (glTF convention)
  float yfov = 0.8f;         // radians, perspective only
  float aspect = 0.0f;       // 0: take the image's aspect ratio
  float xmag = 1.0f;         // orthographic half-extents
  float ymag = 1.0f;
  std::string name;
};

// Every texture of a scene in one pool of 32-bit words (kernels/shared/texture_sample.h): the
// sRGB table first, then each image's levels; TextureRef says where and how to sample.
struct TexturePool {
  std::vector<std::uint32_t> words;  // empty, or starting with gpu::RAIO_SRGB_TABLE_WORDS
  std::vector<gpu::TextureRef> refs;
  std::uint64_t texel_bytes() const;  // bytes of texels, mip levels included (not the table)
};

struct Scene {
  std::string source;                          // file path, or "paper:f9" for built-ins
  std::vector<gpu::Triangle> triangles;        // load order: triangles[i].id == i
  std::vector<gpu::TriangleNormals> normals;   // empty, or one entry per triangle
  std::vector<gpu::Material> materials;        // never empty once loaded
  // Materials that vary per hit or cut out (docs/materials.md): empty, or one per material,
  // and then uvs too; colors and tangents are empty or one per triangle, by Triangle.id.
  std::vector<gpu::ShadingMaterial> shading_materials;
  std::vector<gpu::TriangleUVs> uvs;
  std::vector<gpu::TriangleColors> colors;
  std::vector<gpu::TriangleTangents> tangents;
  TexturePool textures;
  std::vector<gpu::Light> lights;              // may be empty: the renderer adds a default
  std::vector<CameraDesc> cameras;             // may be empty: the renderer frames the bounds
  Bounds bounds;
  std::size_t dropped_degenerate = 0;          // zero-area triangles left out
  std::size_t dropped_nonfinite = 0;           // triangles with NaN/Inf vertices left out
  std::vector<std::string> warnings;           // for the user, printed once by apps/
};

// A neutral grey diffuse material, used where a primitive names none.
gpu::Material default_material();

// Appends a triangle unless it is degenerate or non-finite (then counts it), keeping
// triangles[i].id == i and bounds up to date. normals may be null.
void add_triangle(Scene& scene, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c,
                  std::uint32_t material, const gpu::TriangleNormals* normals);

}  // namespace raio
