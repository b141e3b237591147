// The Python module `raio`: load a scene once, render it many times into NumPy arrays. The
// work is the engine's, driven as `raio render` drives it (render_request.cpp); this file is
// the Python surface: signatures, docstrings, the GIL, Ctrl-C, exceptions and warnings.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <mutex>
#include <optional>

#include "conversions.h"
#include "engine/error.h"
#include "engine/version.h"
#include "look_options.h"
#include "render_cache.h"
#include "render_request.h"
#include "scene_source.h"
#include "suggest.h"

namespace py = pybind11;
using namespace raio::python;

namespace {

const char* kModuleDoc = R"doc(Raio, a hybrid ray tracer (Vulkan compute and a multithreaded CPU path).

    scene = raio.load("paper:f9")            # a .gltf/.glb file, paper:f8, paper:f9, gen:sphere:N
    images, stats = scene.render(width=512, spp=4, backend="cpu,vulkan",
                                 aov=["depth", "normal", "albedo", "primid"])
    images["beauty"]   # float32 H x W x 3, linear radiance (what raio render writes to EXR)
    images["depth"]    # float32 H x W, mean distance along the camera rays that hit, +inf if none
    images["z"]        # float32 H x W, the same as camera-space depth (EXR channel Z)
    images["normal"]   # float32 H x W x 3, mean shading normal (through mirrors: what they show)
    images["albedo"]   # float32 H x W x 3, mean albedo, Open Image Denoise's rules (docs/aov.md)
    images["primid"]   # int32 H x W, sample 0's triangle index in load order, -1 on a miss
    images["alpha"]    # float32 H x W, fraction of camera rays that hit (raio render --alpha)
    stats              # dict: raio render --stats's record (stages, rays, devices, ...)

A scene is loaded once and can be rendered any number of times, with any settings, from any
thread: the image of a render equals `raio render` with the same options (EXR output) bit for
bit. A render keeps what it built for the next one: the acceleration structure (rebuilt when
accel= changes), the devices (remade when backend=, threads=, device= or validation= change)
and the devices' copy of the scene (uploaded again when the background, the environment or
the lights change); stats["reused"] says which were reused. Renders running at once from
several threads each get their own (only one of them keeps its work). The GIL is released while a scene loads and while it renders; Ctrl-C stops a render after
the sample pass in flight and raises KeyboardInterrupt.

camera= chooses the view:
    None                       the scene's first camera (or, with none, one framing the scene)
    2                          the scene's camera 2 (raio render --camera 2)
    {"eye": (ex, ey, ez), "target": (tx, ty, tz), "up": (0, 1, 0), "fov": 45.0, "index": 0}
                               raio render --look-at EX,EY,EZ,TX,TY,TZ,UX,UY,UZ --fov 45
                               --camera 0: every key is optional (eye and target go together;
                               up defaults to +Y; fov is vertical, in degrees, 0 < fov < 180,
                               0 or absent: the camera's own), placed over camera `index`.
height=None follows the width and the camera's aspect ratio, as raio render without --height.

Errors raise raio.Error (a RuntimeError) whose text is the one line raio render prints after
"raio: error: " for the same input; raio.UsageError (also a ValueError) for values out of
range or unknown names, which raio render exits 2 for. e.where names the file or the option.
Vulkan validation (validation=True) counts the layer's messages in stats["validation_messages"]
(counted process-wide: renders running at once share the count) and raises raio.Error on any,
as raio render --validation does. Warnings (a scene's unsupported
features, a device that failed mid-frame while others finished its tiles) are raio.RenderWarning.
)doc";

const char* kRenderDoc = R"doc(Render the scene; returns (images, stats).

images: a dict of NumPy arrays: "beauty" (float32 H x W x 3) and one per name in aov
("depth", "z", "normal", "albedo", "primid", "alpha"). stats: `raio render --stats`'s record as a dict, with
"notes", "backend_reason", "validation" and "validation_messages" added.

The keywords are raio render's options: width, height (None: from the camera's aspect), spp,
depth (mirror bounces), seed, backend (a device list such as "cpu", "vulkan", "cpu,vulkan",
"vulkan:0", "all", "auto", or a list of items), threads (the CPU device's; 0: all), device (the
Vulkan device `vulkan` means), validation, aov, camera (see the module's help), intersect
("watertight", "mt-epsilon"), accel ("auto", "bvh", "list"), balance ("guided", "slabs"),
ambient (a number, R, G, B, or "env": the environment's mean) and background (a number or
R, G, B), environment (an equirectangular image file), environment_rotation (degrees about +Y),
environment_scale, time_limit (seconds; 0: none), crop ((X0, Y0, X1, Y1) pixels of the full
frame, half-open, or raio render's "X0,Y0,X1,Y1") and crop_window ((FX0, FX1, FY0, FY1), pbrt's
normalised form): the arrays then hold the crop's pixels only, as raio render's file does.

exposure (EV stops) and tonemap ("clamp", "pbr-neutral", "agx") are raio render's display
transform for 8-bit files: images["display"] (uint8 H x W x 3, sRGB) holds the bytes
`raio render -o x.png` writes with them. It is there when display=True, or with display=None
(the default) when exposure or tonemap is not the default. "beauty" stays linear, as EXR does.)doc";

PyObject* g_error = nullptr;
PyObject* g_usage_error = nullptr;
PyObject* g_warning = nullptr;

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

void set_error(PyObject* type, const raio::Error& e) {
  py::object error = py::reinterpret_borrow<py::object>(type)(one_line(e.what()));
  error.attr("where") = e.where();
  PyErr_SetObject(type, error.ptr());
}

void warn(const std::string& text) {
  if (PyErr_WarnEx(g_warning, text.c_str(), 1) < 0) throw py::error_already_set();
}

// The cache one render at a time uses: taken out for a render, given back after it (a render
// that finds it taken works without, as every render did before it existed).
struct CacheSlot {
  std::mutex mutex;
  std::unique_ptr<RenderCache> cache;
  std::unique_ptr<RenderCache> take() {
    std::lock_guard<std::mutex> lock(mutex);
    return cache ? std::move(cache) : std::make_unique<RenderCache>();
  }
  void give_back(std::unique_ptr<RenderCache>& c) {
    std::lock_guard<std::mutex> lock(mutex);
    if (!cache) cache = std::move(c);
  }
};

class PyScene {
 public:
  explicit PyScene(raio::Scene scene)
      : scene_(std::make_shared<const raio::Scene>(std::move(scene))), slot_(std::make_shared<CacheSlot>()) {}
  const raio::Scene& scene() const { return *scene_; }

  py::tuple render(long long width, std::optional<long long> height, long long spp, long long depth, long long seed,
                   const py::object& backend, long threads, const std::string& device, bool validation,
                   const py::object& aov, const py::object& camera, const std::string& intersect,
                   const std::string& accel, const std::string& balance, const py::object& ambient,
                   const py::object& background, double time_limit, const py::object& crop,
                   const py::object& crop_window, const py::object& environment, float environment_rotation,
                   float environment_scale, float exposure, const std::string& tonemap,
                   const py::object& display) const {
    RenderRequest r;
    raio::RenderSettings& s = r.settings;
    s.width = to_u32(width, "--width", 1, raio::kMaxImageSide);
    r.height_set = height.has_value();
    if (r.height_set) s.height = to_u32(*height, "--height", 1, raio::kMaxImageSide);
    s.spp = to_u32(spp, "--spp", 1, raio::kMaxSpp);
    s.depth = to_u32(depth, "--depth", 0, raio::kMaxDepth);
    s.seed = to_u32(seed, "--seed", 0, 0xffffffffLL);
    // As raio render parses them, with its "did you mean" suggestion.
    s.method = raio::app::parse_choice(intersect, "--intersect", {"watertight", "mt-epsilon"},
                                       raio::parse_intersect_method);
    s.accel = raio::app::parse_choice(accel, "--accel", {"auto", "bvh", "list"}, raio::parse_accel);
    if (py::isinstance<py::str>(ambient) && ambient.cast<std::string>() == "env")
      s.ambient_from_environment = true;
    else if (!ambient.is_none())
      s.ambient = to_color(ambient, "--ambient");
    if (!background.is_none()) s.background = to_color(background, "--background");
    if (!environment.is_none()) s.environment = py::str(py::module_::import("os").attr("fspath")(environment));
    s.environment_rotation = environment_rotation;
    s.environment_scale = environment_scale;
    r.display = raio::app::display_transform(exposure, tonemap);
    r.display_image = display.is_none() ? !r.display.identity() : display.cast<bool>();
    r.crop = to_box(crop, "--crop");
    r.crop_window = to_box(crop_window, "--crop-window");
    apply_camera(camera, s);
    r.backend.backend = to_device_list(backend);
    raio::validate_threads(threads, "--threads");  // before it narrows to the request's int
    r.backend.threads = int(threads);
    r.backend.device = device;
    r.backend.validation = validation;
    r.aov = to_names(aov, "--aov");
    r.balance = balance;
    r.time_limit = time_limit;

    // The render runs on a thread of its own so that this one, with the GIL released, can
    // look for Ctrl-C (Python's handler only marks the signal for the main thread to see).
    std::atomic<bool> stop{false};
    bool interrupted = false;
    Rendered out;
    {
      py::gil_scoped_release no_gil;
      auto scene = scene_;
      std::unique_ptr<RenderCache> cache = slot_->take();
      struct GiveBack {  // however the render ends, once it has (the future is waited for below)
        CacheSlot& slot;
        std::unique_ptr<RenderCache>& cache;
        ~GiveBack() { slot.give_back(cache); }
      } give_back{*slot_, cache};
      RenderCache& c = *cache;
      auto job = std::async(std::launch::async, [&r, &stop, scene, &c] { return render_scene(*scene, r, stop, c); });
      while (job.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
        if (interrupted) continue;
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) {  // the handler raised (KeyboardInterrupt): finish the pass
          interrupted = true;
          stop = true;
        }
      }
      if (!interrupted) {
        out = job.get();
      } else {
        try {
          job.get();
        } catch (...) {
          // The interrupt is what the caller sees; the render's own failure after it is moot.
        }
      }
    }
    if (interrupted) throw py::error_already_set();
    for (const auto& w : out.warnings) warn(w);
    py::dict images = to_arrays(out, r.aov);
    if (r.display_image) images["display"] = display_array(out);
    return py::make_tuple(images, to_python(out.stats));
  }

 private:
  std::shared_ptr<const raio::Scene> scene_;
  std::shared_ptr<CacheSlot> slot_;
};

PyScene load(const py::object& path, bool allow_external_uris, int scene_index, bool textures) {
  const std::string spec = py::str(py::module_::import("os").attr("fspath")(path));
  raio::GltfOptions gltf;
  gltf.allow_external_uris = allow_external_uris;
  gltf.scene = scene_index;
  gltf.textures = textures;
  raio::Scene scene;
  {
    py::gil_scoped_release no_gil;
    scene = raio::load_scene_spec(spec, gltf);
  }
  // raio render's warning lines, as Python warnings.
  for (const auto& w : scene.warnings) warn(scene.source + ": " + w);
  if (scene.dropped_degenerate || scene.dropped_nonfinite)
    warn(scene.source + ": dropped " + std::to_string(scene.dropped_degenerate) + " zero-area and " +
         std::to_string(scene.dropped_nonfinite) + " non-finite triangles");
  return PyScene(std::move(scene));
}

}  // namespace

PYBIND11_MODULE(raio, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = raio::version();
  m.attr("git_revision") = raio::git_revision();

  // Module-lifetime types: created once, never released (the interpreter owns them at exit).
  auto make_type = [&m](const char* name, const char* doc, PyObject* base) {
    PyObject* type = PyErr_NewExceptionWithDoc((std::string("raio.") + name).c_str(), doc, base, nullptr);
    if (!type) throw py::error_already_set();
    m.attr(name) = py::handle(type);
    return type;
  };
  g_error = make_type("Error", "A failed load or render: the one line raio render prints after 'raio: error: '.",
                      PyExc_RuntimeError);
  const py::tuple usage_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
  g_usage_error = make_type("UsageError", "A value out of range or an unknown name (raio render exits 2 for these).",
                            usage_bases.ptr());
  g_warning = make_type("RenderWarning", "A scene's unsupported feature, or a device that failed mid-frame.",
                        PyExc_UserWarning);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const raio::UsageError& e) {
      set_error(g_usage_error, e);
    } catch (const raio::Error& e) {
      set_error(g_error, e);
    }
  });

  py::class_<PyScene>(m, "Scene", "A loaded scene (raio.load): render it any number of times.")
      .def_property_readonly("source", [](const PyScene& s) { return s.scene().source; })
      .def_property_readonly("triangles", [](const PyScene& s) { return s.scene().triangles.size(); },
                             "Triangles kept (zero-area and non-finite ones are dropped)")
      .def_property_readonly("lights", [](const PyScene& s) { return s.scene().lights.size(); },
                             "Lights in the scene (a render adds a default one when there are none)")
      .def_property_readonly(
          "cameras",
          [](const PyScene& s) {
            std::vector<std::string> names;
            for (const auto& c : s.scene().cameras) names.push_back(c.name);
            return names;
          },
          "The scene's cameras' names, by index (camera=INDEX)")
      .def_property_readonly("warnings", [](const PyScene& s) { return s.scene().warnings; })
      .def("__repr__",
           [](const PyScene& s) {
             return "<raio.Scene '" + s.scene().source + "': " + std::to_string(s.scene().triangles.size()) +
                    " triangles, " + std::to_string(s.scene().cameras.size()) + " camera(s)>";
           })
      .def("render", &PyScene::render, kRenderDoc, py::kw_only(), py::arg("width") = 512,
           py::arg("height") = py::none(), py::arg("spp") = 1, py::arg("depth") = 4, py::arg("seed") = 0,
           py::arg("backend") = "auto", py::arg("threads") = 0, py::arg("device") = "", py::arg("validation") = false,
           py::arg("aov") = py::none(), py::arg("camera") = py::none(), py::arg("intersect") = "watertight",
           py::arg("accel") = "auto", py::arg("balance") = "guided", py::arg("ambient") = py::none(),
           py::arg("background") = py::none(), py::arg("time_limit") = 0.0, py::arg("crop") = py::none(),
           py::arg("crop_window") = py::none(), py::arg("environment") = py::none(),
           py::arg("environment_rotation") = 0.0f, py::arg("environment_scale") = 1.0f, py::arg("exposure") = 0.0f,
           py::arg("tonemap") = "clamp", py::arg("display") = py::none());

  m.def("load", &load,
        "Load a scene: a .gltf or .glb file (a str or os.PathLike), or a built-in name (paper:f8, paper:f9, "
        "gen:sphere:N). scene: which scene of a multi-scene file (-1: its default); textures=False keeps every "
        "material's factors; allow_external_uris lets buffer URIs leave the file's folder (raio render's "
        "--scene, --no-textures, --allow-external-uris).",
        py::arg("path"), py::kw_only(), py::arg("allow_external_uris") = false, py::arg("scene") = -1,
        py::arg("textures") = true);
}
