// Python values to the engine's and back: keyword arguments to a RenderRequest (with the
// CLI's error messages for values out of range), the camera argument, planes to NumPy arrays,
// JSON to dicts and lists.
#pragma once
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "render_request.h"

namespace raio::python {

// An integer option in lo..hi, or UsageError(flag, "V is out of range (lo..hi)"): the CLI's
// words for a value the engine's own validate() cannot see (negative, or past 32 bits).
std::uint32_t to_u32(long long v, const char* flag, long long lo, long long hi);

// camera=: None (the scene's first camera, or auto-framing), an int (its index: --camera N),
// or a dict with any of index, eye + target [+ up], fov (--camera, --look-at, --fov).
void apply_camera(const pybind11::object& camera, RenderSettings& settings);

// A colour argument: a number (grey) or three numbers.
glm::vec3 to_color(const pybind11::object& value, const char* flag);

// aov=: a list of names or one comma-separated string; backend=: a string or a list of items.
std::vector<std::string> to_names(const pybind11::object& value, const char* flag);
std::string to_device_list(const pybind11::object& value);

// crop= / crop_window=: None, raio render's text, or four numbers (joined into that text, so
// the CLI's parser and its messages decide).
std::optional<std::string> to_box(const pybind11::object& value, const char* flag);

pybind11::dict to_arrays(Rendered& r, const std::vector<std::string>& aov);
pybind11::array display_array(Rendered& r);  // uint8 H x W x 3
pybind11::object to_python(const nlohmann::json& j);

}  // namespace raio::python
