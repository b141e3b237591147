// The preview's main loop: scene, job and backends on one side, window, camera and presenter
// on the other. One frame = input, (camera change -> restart), one sample, present, title.
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "backend_choice.h"
#include "camera_controller.h"
#include "config.h"
#include "engine/display_transform.h"
#include "engine/renderer.h"
#include "engine/tile_scheduler.h"
#include "presenter.h"
#include "progressive.h"
#include "window.h"

namespace raio::view {

struct ViewOptions {
  std::string scene = "paper:f9";
  app::BackendRequest backend;
  RenderSettings settings;  // width, height, spp (target), depth, camera, seed, sky
  DisplayTransform display;  // --exposure, --tonemap: the window and PNG screenshots (EXR stays linear)
  std::uint32_t frames = 0;  // scripted mode when > 0
  std::string screenshot;    // scripted mode's output
  std::vector<std::pair<std::uint32_t, int>> keys;  // scripted key presses: (frame, GLFW key)
  bool quiet = false;
};

class Viewer {
 public:
  Viewer(ViewOptions options, ViewConfig config);
  ~Viewer();
  // Runs until Esc, the window closes, or the scripted frames are done.
  void run();

 private:
  void load_scene(const std::string& spec);
  void rebuild_job();
  // Renders on the devices a --backend list names from now on (made on first use, kept).
  void use_devices(const std::string& list);
  void next_devices();  // Tab: cpu -> vulkan -> cpu,vulkan -> cpu
  std::string devices_text() const;  // "cpu+vulkan:0"
  void restart();
  void handle(const Input& input, double dt);
  void act(Action a);
  void update_title(const SampleStats& s, double frame_ms);
  void screenshot(const std::string& path);
  void report(const std::string& line) const;
  // The mean as an 8-bit image shows it: after the display transform (the mean itself when
  // that is the identity).
  const std::vector<glm::vec3>& shown();

  ViewOptions o_;
  RenderSettings live_;  // o_.settings with the keys' changes (kind, depth)
  ViewConfig config_;
  Window window_;
  std::unique_ptr<Presenter> presenter_;
  std::string spec_;
  Scene scene_;
  RenderJob job_;
  CameraDesc home_;
  CameraController camera_;
  Progressive progressive_;
  std::map<std::string, std::unique_ptr<Backend>> devices_;  // by Backend::id, made on first use
  std::vector<std::string> in_use_;                          // ids of the devices rendering now
  std::unique_ptr<TileScheduler> scheduler_;                 // over them
  std::map<std::string, std::uint64_t> loaded_;  // device -> job generation it holds
  std::uint64_t generation_ = 0;
  int shots_ = 0;
  std::vector<glm::vec3> shown_;
};

}  // namespace raio::view
