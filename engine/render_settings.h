// What a user chooses for one render, validated in one place for every front end.
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include <glm/glm.hpp>

#include "camera_override.h"
#include "frame_plan.h"
#include "pixel_rect.h"
#include "prepared_scene.h"
#include "shared/bindings.h"

namespace raio {

struct RenderSettings {
  std::uint32_t width = 512;
  std::uint32_t height = 512;
  std::uint32_t spp = 1;
  std::uint32_t depth = 4;  // mirror bounces after the camera ray
  std::uint32_t seed = 0;
  int camera = -1;  // index into Scene::cameras; -1: the first, or auto-framing if none
  CameraOverride view;  // --look-at, --fov over that camera
  IntersectMethod method = IntersectMethod::watertight;
  Accel accel = Accel::auto_select;
  FrameKind kind = FrameKind::render;
  bool aov = false;    // AOV sums on the devices (docs/aov.md)
  bool alpha = false;  // RenderResult.aov carries the coverage (alone when !aov)
  glm::vec3 ambient{0.0f};        // the paper's ambient light; 0 by default
  // The pixels to render, with the whole image's camera and per-pixel samples; empty: all.
  PixelRect region;
  // Tests: caps every device's tiles (0: the scheduler's rule alone).
  std::size_t max_tile_pixels = 0;
  bool ambient_from_environment = false;  // --ambient env: the environment's mean radiance
  glm::vec3 background{0.0f};     // what camera and mirror rays that miss see (no environment)
  std::string environment;        // equirectangular image (EXR, HDR, ...); empty: none
  float environment_rotation = 0.0f;  // degrees about +Y
  float environment_scale = 1.0f;
};

// Throws raio::Error naming the offending setting (where = "--width" etc).
void validate(const RenderSettings& s);

// The enums' names on the command line, parsed and printed in one place for every front end.
// The parsers throw Error("--intersect" / "--accel", ...) listing the names.
IntersectMethod parse_intersect_method(const std::string& text);
const char* intersect_method_name(IntersectMethod m);  // watertight, mt-epsilon
Accel parse_accel(const std::string& text);
const char* accel_name(Accel a);  // auto, list, bvh
// CPU threads asked for on a command line (--threads); 0 means all hardware threads.
// Throws raio::Error(flag, ...) outside 0..kMaxThreads (min_threads..kMaxThreads).
void validate_threads(long threads, const char* flag = "--threads", long min_threads = 0);

inline constexpr std::uint32_t kMaxImageSide = 32768;
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 28;
// oneTBB (and the OS) fail in odd ways far above any machine's core count (70000 threads
// rendered, then crashed at exit).
inline constexpr long kMaxThreads = 4096;
inline constexpr std::uint32_t kMaxSpp = 1u << 20;
// --depth's limit is the one the kernels' counter buffer tracks (shared/bindings.h owns it).
inline constexpr std::uint32_t kMaxDepth = gpu::RAIO_MAX_DEPTH;

}  // namespace raio
