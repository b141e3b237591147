// One render of a loaded scene for the Python module, in plain C++ (no Python types): the
// request as the CLI's options would make it, and the image as separate planes ready to
// become NumPy arrays. The engine does the work exactly as `raio render` has it done
// (apps/raio/render_command.cpp): make_render_job, the backend choice of apps/common, the tile
// scheduler, render_frame with a sink, stats_json; with a RenderCache, over the fitted scene
// and devices an earlier render of the scene left (render_cache.h).
#pragma once
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backend_choice.h"
#include "engine/display_transform.h"
#include "engine/render_settings.h"
#include "engine/scene.h"

namespace raio::python {

struct RenderRequest {
  RenderSettings settings;    // width, spp, depth, seed, camera, view, method, accel, colours
  bool height_set = false;    // else the height follows the width and the camera's aspect
  app::BackendRequest backend;
  std::vector<std::string> aov;  // depth, z, normal, albedo, primid, alpha, in the order asked for
  std::string balance = "guided";
  double time_limit = 0.0;    // seconds; 0: none
  std::optional<std::string> crop, crop_window;  // --crop / --crop-window's text
  DisplayTransform display;   // --exposure, --tonemap: for the display image
  bool display_image = false; // also the 8-bit sRGB image raio render writes to PNG
};

// The image, row-major from the top, one plane per output; AOV planes are empty unless asked.
struct Rendered {
  std::uint32_t width = 0, height = 0;  // of the crop, when one was asked for
  std::vector<float> beauty;          // width x height x 3, linear radiance
  std::vector<float> depth;           // width x height, mean hit distance, +inf where nothing was hit
  std::vector<float> z;               // width x height, mean camera-space depth, +inf likewise
  std::vector<float> alpha;           // width x height, the fraction of camera rays that hit
  std::vector<float> normal;          // width x height x 3
  std::vector<float> albedo;          // width x height x 3
  std::vector<std::int32_t> primid;   // width x height, -1 on a miss
  std::vector<std::uint8_t> display;  // width x height x 3, sRGB codes after the display transform
  nlohmann::json stats;               // `raio render --stats`'s record, plus notes and the backend reason
  std::vector<std::string> warnings;  // devices that failed mid-frame (the CLI's warning lines)
};

struct RenderCache;

// Throws raio::Error / raio::UsageError with the CLI's messages. stop: set to end the render
// after the sample pass in flight (Ctrl-C in Python); may be set from another thread.
// cache: what earlier renders of this scene left, used and updated (one render at a time).
Rendered render_scene(const Scene& scene, const RenderRequest& request, const std::atomic<bool>& stop,
                      RenderCache& cache);

}  // namespace raio::python
