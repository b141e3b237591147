#include "stability_cases.h"

#include <algorithm>
#include <cmath>

#include "engine/error.h"
#include "shared/stages.h"
#include "shared/triangle_intersect.h"

namespace raio {
namespace {

// A rotated frame: mesh coordinates are never axis-aligned, so rounding is not trivially exact.
struct Frame {
  glm::dvec3 u, v, n, origin;
  glm::dvec3 at(double s, double t, double h = 0.0) const { return origin + s * u + t * v + h * n; }
};

Frame rotated_frame(const glm::dvec3& origin) {
  const glm::dvec3 a = glm::normalize(glm::dvec3(1.0, 2.0, 3.0));
  const double ang = 0.5;
  auto rot = [&](const glm::dvec3& x) {  // Rodrigues
    return x * std::cos(ang) + glm::cross(a, x) * std::sin(ang) + a * glm::dot(a, x) * (1.0 - std::cos(ang));
  };
  return {rot({1, 0, 0}), rot({0, 1, 0}), rot({0, 0, 1}), origin};
}

gpu::Material diffuse(float albedo, float mirror = 0.0f) {
  gpu::Material m = default_material();
  m.diffuse = glm::vec3(albedo);
  m.specular = glm::vec3(0.0f);
  m.ambient = glm::vec3(0.0f);
  m.mirror = glm::vec3(mirror);
  return m;
}

gpu::Light directional(const glm::dvec3& travel, float lux) {
  gpu::Light l{};
  l.type = gpu::RAIO_LIGHT_DIRECTIONAL;
  l.direction = glm::vec3(glm::normalize(travel));
  l.intensity = glm::vec3(lux);
  return l;
}

Scene base_scene(const std::string& name, float mirror = 0.0f) {
  Scene s;
  s.source = "stability:" + name;
  s.materials.push_back(diffuse(0.8f, mirror));
  return s;
}

// Orthographic camera looking along `fwd` with `up`, centred at `eye`, half-height ymag.
CameraDesc ortho(const glm::dvec3& eye, const glm::dvec3& fwd, const glm::dvec3& up, double ymag) {
  CameraDesc c;
  c.projection = CameraDesc::Projection::orthographic;
  const glm::dvec3 z = -glm::normalize(fwd);
  const glm::dvec3 y = glm::normalize(up - z * glm::dot(up, z));
  const glm::dvec3 x = glm::cross(y, z);
  c.to_world = glm::mat4(glm::vec4(glm::vec3(x), 0), glm::vec4(glm::vec3(y), 0), glm::vec4(glm::vec3(z), 0),
                         glm::vec4(glm::vec3(eye), 1));
  c.ymag = float(ymag);
  c.name = "stability";
  return c;
}

// A cells_s x cells_t grid over [s0, s0 + cells_s * ds] x [t0, ...] in the frame, each cell
// split along alternating diagonals; height(i, j) displaces vertices along the normal.
template <class H>
void add_grid(Scene& sc, const Frame& f, double s0, double t0, double ds, double dt, int cells_s, int cells_t, H height) {
  auto p = [&](int i, int j) { return glm::vec3(f.at(s0 + i * ds, t0 + j * dt, height(i, j))); };
  for (int j = 0; j < cells_t; ++j)
    for (int i = 0; i < cells_s; ++i) {
      const glm::vec3 a = p(i, j), b = p(i + 1, j), c = p(i + 1, j + 1), d = p(i, j + 1);
      if ((i + j) % 2) {
        add_triangle(sc, a, b, c, 0, nullptr);
        add_triangle(sc, a, c, d, 0, nullptr);
      } else {
        add_triangle(sc, a, b, d, 0, nullptr);
        add_triangle(sc, b, c, d, 0, nullptr);
      }
    }
}
auto flat = [](int, int) { return 0.0; };

RenderSettings settings_for(std::uint32_t side) {
  RenderSettings s;
  s.width = side;
  s.height = side;
  s.spp = 1;
  s.depth = 1;
  s.aov = true;
  s.method = IntersectMethod::watertight;
  s.accel = Accel::bvh;
  return s;
}

// The view covers `half` units either side of the frame's origin; grid vertices sit exactly
// on pixel centres (one cell = 2 pixels), so pixel rays run through shared edges and
// vertices. The grid reaches 3 cells past the view on every side.
StabilityCase grid_case(const std::string& name, const std::string& what, std::uint32_t side, double half,
                        const glm::dvec3& origin, float mirror = 0.0f) {
  StabilityCase c;
  c.name = name;
  c.description = what;
  c.scene = base_scene(name, mirror);
  c.settings = settings_for(side);
  const Frame f = rotated_frame(origin);
  const double pix = 2.0 * half / side;
  const double first = -half + 0.5 * pix - 6.0 * pix;  // pixel centre 0, 3 cells back
  const int cells = int(side) / 2 + 6;
  add_grid(c.scene, f, first, first, 2 * pix, 2 * pix, cells, cells, flat);
  const double h = 0.5 * half * 2.0;
  c.scene.cameras.push_back(ortho(f.at(0, 0, h), -f.n, f.v, half));
  c.scene.lights.push_back(directional(-(f.n * 0.5 + f.u * std::sqrt(0.75)), 3.0f));  // 60 degrees off the normal
  c.expected_depth = h;
  return c;
}

}  // namespace

std::vector<StabilityCase> stability_cases(std::uint32_t side, std::uint32_t accumulation_spp) {
  if (side < 8 || side % 2) throw Error("--width", "stability cases need an even image side of at least 8 pixels");
  std::vector<StabilityCase> out;
  out.push_back(grid_case("shared_edges", "rays through the shared edges and vertices of a grid, unit scale", side, 1.0,
                          {0.1, 0.2, 0.3}));
  out.push_back(grid_case("tiny_scale", "the same grid 100 times smaller (triangles of 1e-3 units)", side, 0.01,
                          {0.001, 0.002, 0.003}));
  for (double d : {1e3, 1e4, 1e5, 1e6, 1e7}) {
    char name[32];
    std::snprintf(name, sizeof name, "far_%.0e", d);
    out.push_back(grid_case(name, "the grid (100 units wide) moved " + std::string(name + 4) + " units from the origin",
                            side, 50.0, glm::normalize(glm::dvec3(0.6, 0.7, 0.38)) * d));
  }
  // Grazing: an orthographic view descending at `deg` onto a grid that is long along v.
  // The same grid at a tenth of the size tells the determinant threshold (2 x area x cos < 1e-3
  // for mt-epsilon) apart from the angle: its triangles pass the test at normal incidence.
  const struct { double deg, scale; const char* name; } grazing[] = {
      {5.0, 1.0, "grazing_5deg"}, {1.0, 1.0, "grazing_1deg"}, {1.0, 0.1, "grazing_1deg_small"}};
  for (const auto& g : grazing) {
    StabilityCase c;
    c.name = g.name;
    char what[128];
    std::snprintf(what, sizeof what, "camera rays meeting a grid %g degrees above its plane, view %g units tall", g.deg,
                  2.0 * g.scale);
    c.description = what;
    c.scene = base_scene(c.name);
    c.settings = settings_for(side);
    const Frame f = rotated_frame({0.1, 0.2, 0.3});
    const double a = g.deg * M_PI / 180.0, half = g.scale;
    const double len = 2.0 * half / std::sin(a);  // extent along v the view sees
    const int cells = int(side) / 2 + 6;
    add_grid(c.scene, f, -1.3 * half, -0.65 * len, 2.6 * half / cells, 1.3 * len / cells, cells, cells, flat);
    const glm::dvec3 fwd = -f.n * std::sin(a) + f.v * std::cos(a);
    c.scene.cameras.push_back(ortho(f.at(0, 0) - fwd * len, fwd, f.n, half));
    c.scene.lights.push_back(directional(-(f.n * 0.5 + f.u * std::sqrt(0.75)), 3.0f));
    out.push_back(std::move(c));
  }
  {  // Thin: strips 1/4 pixel tall, each split into two needles about 300:1.
    StabilityCase c;
    c.name = "thin_strips";
    c.description = "needle triangles (aspect about 300:1), four strips per pixel row";
    c.scene = base_scene(c.name);
    c.settings = settings_for(side);
    const Frame f = rotated_frame({0.1, 0.2, 0.3});
    const double pix = 2.0 / side;
    const int strips = int(side) * 4 + 16;
    add_grid(c.scene, f, -1.2, -1.0 - 2 * pix, 2.4, pix / 4, 1, strips, flat);
    c.scene.cameras.push_back(ortho(f.at(0, 0, 1.0), -f.n, f.v, 1.0));
    c.scene.lights.push_back(directional(-(f.n * 0.5 + f.u * std::sqrt(0.75)), 3.0f));
    c.expected_depth = 1.0;
    out.push_back(std::move(c));
  }
  {  // Coplanar: two triangulations of one plane; shadow rays start on one, leave through the other.
    StabilityCase c = grid_case("coplanar_layers", "two different triangulations of one plane, lit 60 degrees off", side,
                                1.0, {0.1, 0.2, 0.3});
    const Frame f = rotated_frame({0.1, 0.2, 0.3});
    const int cells = int(side) / 3 + 6;
    const double d = 2.6 / cells;
    add_grid(c.scene, f, -1.3 + 0.37 * d, -1.3 + 0.21 * d, d, d, cells, cells, flat);
    c.single_layer = false;
    out.push_back(std::move(c));
  }
  {  // Nearly coplanar: vertices lifted by up to 1e-4 of a cell, light 80 degrees off.
    StabilityCase c = grid_case("nearly_coplanar", "grid with vertices lifted by <=1e-4 cell, light 80 degrees off", side,
                                1.0, {0.1, 0.2, 0.3});
    c.scene.triangles.clear();
    c.scene.bounds = {};
    const Frame f = rotated_frame({0.1, 0.2, 0.3});
    const double pix = 2.0 / side;
    const int cells = int(side) / 2 + 6;
    auto bump = [&](int i, int j) { return 2 * pix * 1e-4 * std::sin(12.9898 * i + 78.233 * j); };
    add_grid(c.scene, f, -1.0 + 0.5 * pix - 6 * pix, -1.0 + 0.5 * pix - 6 * pix, 2 * pix, 2 * pix, cells, cells, bump);
    const double a = 80.0 * M_PI / 180.0;
    c.scene.lights = {directional(-(f.n * std::cos(a) + f.u * std::sin(a)), 3.0f)};
    c.expected_depth = 0.0;  // the bumps change the depth by design
    out.push_back(std::move(c));
  }
  {  // Mirror: the nearly coplanar grid as a half mirror seen 30 degrees off its normal.
    StabilityCase c = grid_case("mirror_self", "half-mirror nearly coplanar grid seen 30 degrees off: reflection rays",
                                side, 1.0, {0.1, 0.2, 0.3}, 0.5f);
    c.scene.triangles.clear();
    c.scene.bounds = {};
    const Frame f = rotated_frame({0.1, 0.2, 0.3});
    const int cells = int(side) / 2 + 10;
    auto bump = [&](int i, int j) { return 4.0 / side * 1e-4 * std::sin(12.9898 * i + 78.233 * j); };
    add_grid(c.scene, f, -1.6, -1.6, 3.2 / cells, 3.2 / cells, cells, cells, bump);
    const double a = 30.0 * M_PI / 180.0;
    const glm::dvec3 fwd = -f.n * std::cos(a) + f.u * std::sin(a);
    c.scene.cameras = {ortho(f.at(0, 0) - fwd * 2.0, fwd, f.v, 1.0)};
    c.mirror = true;
    c.expected_depth = 0.0;
    out.push_back(std::move(c));
  }
  {  // Float accumulation: every sample of a pixel has the same radiance; the mean must not move.
    StabilityCase c = grid_case("float_accumulation", "one pixel value summed " + std::to_string(accumulation_spp) +
                                                          " times in the float film", 8, 1.0, {0.1, 0.2, 0.3});
    c.settings.spp = accumulation_spp;
    c.settings.aov = true;
    c.accumulation = true;
    c.expected_depth = 0.0;
    c.single_layer = false;  // the ray set only knows pixel centres; counted in shared_edges
    out.push_back(std::move(c));
  }
  return out;
}

StabilityCounts evaluate_stability(const StabilityCase& c, const RenderResult& r, const RenderResult* one) {
  StabilityCounts k;
  k.pixels = r.image.size();
  if (r.aov.size() != r.image.size()) throw Error(c.name, "the render has no AOVs");
  std::vector<float> lum;
  for (std::size_t i = 0; i < r.image.size(); ++i)
    if (r.aov[i].primid == gpu::RAIO_NO_HIT)
      ++k.holes;
    else
      lum.push_back(r.image[i].g);
  if (!lum.empty()) {
    std::vector<float> sorted = lum;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const float med = sorted[sorted.size() / 2];
    for (float v : lum) k.acne += (v < 0.5f * med) || (c.mirror && v > 1.25f * med);
  }
  if (c.expected_depth > 0.0)
    for (const auto& a : r.aov)
      if (a.primid != gpu::RAIO_NO_HIT)
        k.drift = std::max(k.drift, std::abs(double(a.depth) - c.expected_depth) / c.expected_depth);
  if (c.accumulation) {
    if (!one || one->image.size() != r.image.size()) throw Error(c.name, "needs a 1-sample render to compare with");
    for (std::size_t i = 0; i < r.image.size(); ++i)
      if (one->image[i].g > 0.0f)
        k.drift = std::max(k.drift, std::abs(double(r.image[i].g) - double(one->image[i].g)) / double(one->image[i].g));
  }
  return k;
}

std::size_t count_double_hits(const RenderJob& job) {
  gpu::FrameParams fp = frame_params(job);
  fp.spp = 1;
  fp.sample_index = 0;
  const std::size_t pixels = std::size_t(fp.width) * fp.height;
  std::size_t doubles = 0;
  const bool mt = job.settings.method == IntersectMethod::mt_epsilon;
  for (std::size_t px = 0; px < pixels; ++px) {
    const gpu::RayItem ray = gpu::raygen_item(fp, job.camera, std::uint32_t(px));
    const gpu::WatertightRay wr = gpu::watertight_setup(ray.dir);
    int hits = 0;
    for (const auto& t : job.prepared.triangles) {
      glm::vec3 tuv;
      const bool hit = mt ? gpu::intersect_mt_epsilon(ray.origin, ray.dir, t.v0, t.v1, t.v2, ray.tmax, tuv)
                          : gpu::intersect_watertight(wr, ray.origin, t.v0, t.v1, t.v2, ray.tmax, tuv);
      hits += hit;
      if (hits > 1) break;
    }
    doubles += hits > 1;
  }
  return doubles;
}

}  // namespace raio
