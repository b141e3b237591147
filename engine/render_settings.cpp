#include "render_settings.h"

#include <cmath>
#include <string>

#include "error.h"

namespace raio {

void validate(const RenderSettings& s) {
  auto side = [](const char* flag, std::uint32_t v) {
    if (v == 0 || v > kMaxImageSide)
      throw UsageError(flag, std::to_string(v) + " is out of range (1.." + std::to_string(kMaxImageSide) + ")");
  };
  side("--width", s.width);
  side("--height", s.height);
  if (std::uint64_t(s.width) * s.height > kMaxImagePixels)
    throw UsageError("--width x --height", std::to_string(std::uint64_t(s.width) * s.height) +
                                          " pixels: more than the limit of 2^28 (268435456)");
  if (s.spp == 0 || s.spp > kMaxSpp)
    throw UsageError("--spp", std::to_string(s.spp) + " is out of range (1.." + std::to_string(kMaxSpp) + ")");
  if (!s.region.empty() && (std::uint64_t(s.region.x) + s.region.w > s.width || std::uint64_t(s.region.y) + s.region.h > s.height))
    throw UsageError("region", s.region.text() + " lies outside the " + std::to_string(s.width) + "x" +
                                   std::to_string(s.height) + " image");
  auto finite3 = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite3(s.background) || s.background.x < 0 || s.background.y < 0 || s.background.z < 0)
    throw UsageError("--background", "must be three finite numbers >= 0");
  if (!finite3(s.ambient) || s.ambient.x < 0 || s.ambient.y < 0 || s.ambient.z < 0)
    throw UsageError("--ambient", "must be finite and >= 0 (or 'env')");
  if (!std::isfinite(s.environment_rotation)) throw UsageError("--environment-rotation", "must be a finite number of degrees");
  if (!std::isfinite(s.environment_scale) || s.environment_scale < 0)
    throw UsageError("--environment-scale", "must be a finite number >= 0");
  if (s.ambient_from_environment && s.environment.empty())
    throw UsageError("--ambient", "'env' needs --environment FILE");
  if (s.camera < -1)
    throw UsageError("--camera", std::to_string(s.camera) + " is not a camera index (-1: the first, or auto-framed)");
  validate(s.view);
  if (s.depth > kMaxDepth)
    throw UsageError("--depth", std::to_string(s.depth) + " is out of range (0.." + std::to_string(kMaxDepth) + ")");
}

IntersectMethod parse_intersect_method(const std::string& t) {
  if (t == "watertight") return IntersectMethod::watertight;
  if (t == "mt-epsilon") return IntersectMethod::mt_epsilon;
  throw UsageError("--intersect", "unknown method '" + t + "' (watertight, mt-epsilon)");
}

const char* intersect_method_name(IntersectMethod m) {
  return m == IntersectMethod::watertight ? "watertight" : "mt-epsilon";
}

Accel parse_accel(const std::string& t) {
  if (t == "auto") return Accel::auto_select;
  if (t == "bvh") return Accel::bvh;
  if (t == "list") return Accel::list;
  throw UsageError("--accel", "unknown acceleration '" + t + "' (auto, bvh, list)");
}

const char* accel_name(Accel a) {
  switch (a) {
    case Accel::list: return "list";
    case Accel::bvh: return "bvh";
    default: return "auto";
  }
}

void validate_threads(long threads, const char* flag, long min_threads) {
  if (threads < min_threads || threads > kMaxThreads)
    throw UsageError(flag, std::to_string(threads) + " is out of range (" + std::to_string(min_threads) + ".." +
                          std::to_string(kMaxThreads) + (min_threads == 0 ? "; 0: all hardware threads)" : ")"));
}

}  // namespace raio
