#include "viewer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "engine/camera_setup.h"
#include "engine/error.h"
#include "engine/image_io.h"
#include "scene_source.h"

namespace raio::view {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

const char* kind_name(FrameKind k) {
  switch (k) {
    case FrameKind::fill_x: return "F5 fill_x";
    case FrameKind::fill_y: return "F6 fill_y";
    case FrameKind::ray_direction: return "F7 ray directions";
    default: return "render";
  }
}

std::string numbered(std::string pattern, int n) {
  const auto at = pattern.find("{n}");
  if (at != std::string::npos) pattern.replace(at, 3, std::to_string(n));
  return pattern;
}

}  // namespace

Viewer::Viewer(ViewOptions options, ViewConfig config)
    : o_(std::move(options)),
      live_(o_.settings),
      config_(std::move(config)),
      window_(o_.settings.width, o_.settings.height, "raio-view") {
  presenter_ = std::make_unique<Presenter>(window_.get(), o_.backend.device, o_.backend.validation,
                                           o_.settings.width, o_.settings.height);
  load_scene(o_.scene);
  // The devices are made after the scene so a bad scene fails before a slow device start.
  use_devices(o_.backend.backend);
}

Viewer::~Viewer() = default;

void Viewer::report(const std::string& line) const {
  if (!o_.quiet) std::printf("raio-view: %s\n", line.c_str());
  std::fflush(stdout);
}

void Viewer::load_scene(const std::string& spec) {
  Scene scene = load_scene_spec(spec);
  if (!o_.quiet)
    for (const auto& w : scene.warnings) std::fprintf(stderr, "raio-view: warning: %s: %s\n", scene.source.c_str(), w.c_str());
  spec_ = spec;
  scene_ = std::move(scene);
  // The camera R returns to: the one `raio render` picks for the same --camera.
  const int index = o_.settings.camera;
  if (index >= 0 && std::size_t(index) < scene_.cameras.size())
    home_ = scene_.cameras[std::size_t(index)];
  else if (index < 0 && !scene_.cameras.empty())
    home_ = scene_.cameras.front();
  else
    home_ = auto_frame(scene_.bounds);
  camera_.reset(home_, scene_.bounds);
  rebuild_job();
}

void Viewer::rebuild_job() {
  job_ = make_render_job(scene_, live_);  // throws on a bad --camera index, as raio render does
  job_.camera = make_camera(camera_.desc(), live_.width, live_.height);
  ++generation_;
  if (scheduler_) restart();
}

void Viewer::use_devices(const std::string& list) {
  app::BackendRequest req = o_.backend;
  req.backend = list;
  const app::DevicePlan plan = app::plan_devices(req);
  if (!plan.reason.empty()) report("devices " + list + " (" + plan.reason + ")");
  std::vector<Backend*> chosen;
  for (const std::string& id : plan.ids) {
    // A Vulkan device that is the presenter's renders through the presenter's context.
    if (!devices_.count(id)) devices_[id] = app::make_device(id, req, presenter_->context());
    chosen.push_back(devices_.at(id).get());
  }
  in_use_ = plan.ids;
  scheduler_ = std::make_unique<TileScheduler>(chosen);
  restart();
}

void Viewer::next_devices() {
  static const char* const kCycle[] = {"cpu", "vulkan", "cpu,vulkan"};
  app::BackendRequest req = o_.backend;
  std::size_t at = std::size(kCycle);
  for (std::size_t i = 0; i < std::size(kCycle) && at == std::size(kCycle); ++i) {
    req.backend = kCycle[i];
    try {
      if (app::plan_devices(req).ids == in_use_) at = i;
    } catch (const Error&) {
    }
  }
  const char* next = kCycle[(at + 1) % std::size(kCycle)];
  try {
    use_devices(next);
  } catch (const Error& e) {  // keep previewing on the devices that work
    std::fprintf(stderr, "raio-view: warning: cannot switch to %s: %s\n", next, e.what());
  }
}

std::string Viewer::devices_text() const {
  std::string out;
  for (const std::string& id : in_use_) out += (out.empty() ? "" : "+") + id;
  return out;
}

void Viewer::restart() {
  for (const std::string& id : in_use_) {
    if (loaded_[id] == generation_) continue;
    devices_.at(id)->load_scene(job_.prepared);
    loaded_[id] = generation_;
  }
  progressive_.restart(job_, *scheduler_);
}

void Viewer::act(Action a) {
  switch (a) {
    case Action::quit: window_.close(); return;
    case Action::reset_camera:
      camera_.reset();
      job_.camera = make_camera(camera_.desc(), job_.settings.width, job_.settings.height);
      restart();
      return;
    case Action::switch_backend: next_devices(); return;
    case Action::screenshot: screenshot(numbered(config_.screenshot, ++shots_)); return;
    case Action::depth_up:
    case Action::depth_down: {
      std::uint32_t& d = live_.depth;
      if (a == Action::depth_up && d < kMaxDepth) ++d;
      if (a == Action::depth_down && d > 0) --d;
      job_.settings.depth = d;
      restart();
      return;
    }
    case Action::test_fill_x:
    case Action::test_fill_y:
    case Action::test_ray_direction:
      live_.kind = a == Action::test_fill_x   ? FrameKind::fill_x
                           : a == Action::test_fill_y ? FrameKind::fill_y
                                                      : FrameKind::ray_direction;
      rebuild_job();
      return;
    case Action::scene_f8:
    case Action::scene_f9:
      live_.kind = FrameKind::render;
      load_scene(a == Action::scene_f8 ? "paper:f8" : "paper:f9");
      return;
    default: return;  // fly keys act while held, in handle()
  }
}

void Viewer::handle(const Input& in, double dt) {
  for (int key : in.pressed) {
    auto it = config_.keys.find(key);
    if (it != config_.keys.end()) act(it->second);
  }
  const float h = float(job_.settings.height);
  bool moved = false;
  if (in.orbit_dx != 0 || in.orbit_dy != 0) {
    camera_.orbit(float(in.orbit_dx) / h, float(in.orbit_dy) / h);
    moved = true;
  }
  if (in.pan_dx != 0 || in.pan_dy != 0) {
    camera_.pan(float(in.pan_dx) / h, float(in.pan_dy) / h);
    moved = true;
  }
  if (in.scroll != 0) {
    camera_.zoom(float(in.scroll));
    moved = true;
  }
  glm::vec3 fly(0.0f);
  for (const auto& [key, action] : config_.keys) {
    if (!window_.key_down(key)) continue;
    switch (action) {
      case Action::fly_forward: fly.z += 1; break;
      case Action::fly_back: fly.z -= 1; break;
      case Action::fly_right: fly.x += 1; break;
      case Action::fly_left: fly.x -= 1; break;
      case Action::fly_up: fly.y += 1; break;
      case Action::fly_down: fly.y -= 1; break;
      default: break;
    }
  }
  if (fly != glm::vec3(0.0f)) {
    // dt is capped so one slow frame (a backend switch) does not throw the camera away.
    camera_.fly(fly * config_.fly_speed * float(std::min(dt, 0.1)));
    moved = true;
  }
  if (moved) {
    job_.camera = make_camera(camera_.desc(), job_.settings.width, job_.settings.height);
    restart();
  }
}

void Viewer::update_title(const SampleStats& s, double frame_ms) {
  char buf[512];
  std::string stages;
  for (const auto& st : s.stages) {
    std::snprintf(buf, sizeof buf, "%s%s %.1f", stages.empty() ? "" : ", ", st.name.c_str(), st.ms);
    stages += buf;
  }
  // Each device and its share of the sample: "cpu 62% + vulkan:0 38%"; one device and its name.
  std::string devices;
  if (s.devices.size() == 1) {
    devices = s.devices[0].id + " (" + s.devices[0].device + ")";
  } else {
    for (const DeviceStats& d : s.devices) {
      std::snprintf(buf, sizeof buf, "%s%s %.0f%%", devices.empty() ? "" : " + ", d.id.c_str(), 100.0 * d.share);
      devices += buf;
    }
  }
  std::snprintf(buf, sizeof buf, "raio-view | %s%s%s | %s | %u/%u spp | frame %.1f ms (%.1f fps) | %s ms | depth %u",
                spec_.c_str(), job_.settings.kind == FrameKind::render ? "" : " ",
                job_.settings.kind == FrameKind::render ? "" : kind_name(job_.settings.kind), devices.c_str(),
                progressive_.samples(), progressive_.target(), frame_ms, frame_ms > 0 ? 1000.0 / frame_ms : 0.0,
                stages.c_str(), job_.settings.depth);
  window_.set_title(buf);
}

const std::vector<glm::vec3>& Viewer::shown() {
  if (o_.display.identity()) return progressive_.mean();
  shown_ = progressive_.mean();
  apply_display_transform(shown_, o_.display);
  return shown_;
}

void Viewer::screenshot(const std::string& path) {
  RenderResult r;
  r.width = job_.settings.width;
  r.height = job_.settings.height;
  // As raio render writes the format: linear ones (EXR) untouched, 8-bit ones as shown.
  r.image = check_output_path(path, {}).linear ? progressive_.mean() : shown();
  write_image(path, r, {});
  report("screenshot " + path + " (" + std::to_string(progressive_.samples()) + " spp, " + devices_text() + ")");
}

void Viewer::run() {
  const bool scripted = o_.frames > 0;
  SampleStats last;
  double frame_ms = 0.0, render_sum = 0.0, present_sum = 0.0, frame_sum = 0.0;
  std::uint32_t frames = 0, timed = 0;
  auto previous = Clock::now();
  auto last_present = Clock::now();
  std::uint32_t presented_samples = UINT32_MAX;
  while (!window_.should_close()) {
    const bool idle = progressive_.converged() && presented_samples == progressive_.samples() && !scripted;
    window_.process_events(idle, 0.25);
    const auto start = Clock::now();
    const double dt = std::chrono::duration<double>(start - previous).count();
    previous = start;
    Input input = window_.take_input();
    // Scripted presses go through the same bindings as real ones, before that frame's sample.
    for (const auto& [frame, key] : o_.keys)
      if (frame == frames) input.pressed.push_back(key);
    handle(input, dt);
    if (window_.should_close()) break;

    const bool rendering = !progressive_.converged();
    if (rendering) last = progressive_.step(job_, *scheduler_);
    // Idle: re-present now and then so an exposed window never shows stale content for long.
    if (rendering || presented_samples != progressive_.samples() || scripted || ms_since(last_present) > 250.0) {
      const bool final_frame = scripted && frames + 1 == o_.frames;
      const auto p0 = Clock::now();
      presenter_->present(shown(), final_frame);
      const double present_ms = ms_since(p0);
      last_present = Clock::now();
      presented_samples = progressive_.samples();
      frame_ms = ms_since(start);
      ++frames;
      // The first frame pays for pipeline JIT and first-touch allocation: not a steady frame.
      if (frames > 1 || o_.frames == 1) {
        render_sum += last.ms;
        present_sum += present_ms;
        frame_sum += frame_ms;
        ++timed;
      }
      if (rendering) update_title(last, frame_ms);
    }
    if (scripted && frames == o_.frames) {
      if (presenter_->readback_mismatches())
        throw Error("present", "the presented image differs from the uploaded one in " +
                                     std::to_string(presenter_->readback_mismatches()) + " pixels");
      screenshot(o_.screenshot);
      char buf[1024];
      const double n = std::max<double>(timed, 1);
      std::string descriptions;
      for (const std::string& id : in_use_) descriptions += (descriptions.empty() ? "" : "; ") + devices_.at(id)->device();
      std::snprintf(buf, sizeof buf,
                    "%s on %s (%s), %ux%u, depth %u, %u frames, %u spp: %.1f ms per frame (%.1f fps; render %.1f ms, "
                    "present %.1f ms; %u frames after the first), presented image read back from the %s swapchain: "
                    "identical",
                    spec_.c_str(), devices_text().c_str(), descriptions.c_str(), job_.settings.width,
                    job_.settings.height, job_.settings.depth, frames, progressive_.samples(), frame_sum / n, 1000.0 * n / frame_sum,
                    render_sum / n, present_sum / n, timed, presenter_->format_name().c_str());
      std::string line = buf;
      if (last.devices.size() > 1) {
        line += "; last sample's shares:";
        for (const DeviceStats& d : last.devices) {
          std::snprintf(buf, sizeof buf, " %s %.0f%%", d.id.c_str(), 100.0 * d.share);
          line += buf;
        }
      }
      // The presenter's context is held by a backend too: one Vulkan device presents and renders.
      if (presenter_->context().use_count() > 1) line += "; presenting and rendering on one Vulkan device";
      report(line);
      break;
    }
  }
}

}  // namespace raio::view
