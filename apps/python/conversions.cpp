#include "conversions.h"

#include <memory>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "engine/camera_override.h"
#include "engine/error.h"
#include "look_options.h"

namespace py = pybind11;

namespace raio::python {
namespace {

glm::vec3 to_vec3(const py::handle& value, const char* flag, const char* what) {
  std::vector<float> v;
  try {
    v = value.cast<std::vector<float>>();
  } catch (const py::cast_error&) {
    throw UsageError(flag, std::string(what) + " must be three numbers");
  }
  if (v.size() != 3) throw UsageError(flag, std::string(what) + " must be three numbers");
  return {v[0], v[1], v[2]};
}

// A plane moved into a NumPy array without a copy: the vector lives in the array's capsule.
template <typename T>
py::array plane(std::vector<T>& data, std::uint32_t h, std::uint32_t w, std::size_t channels) {
  auto* owner = new std::vector<T>(std::move(data));
  py::capsule free_when_done(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  std::vector<py::ssize_t> shape = {py::ssize_t(h), py::ssize_t(w)};
  if (channels > 1) shape.push_back(py::ssize_t(channels));
  return py::array_t<T>(shape, owner->data(), free_when_done);
}

}  // namespace

std::uint32_t to_u32(long long v, const char* flag, long long lo, long long hi) {
  if (v < 0 || v > 0xffffffffLL)
    throw UsageError(flag, std::to_string(v) + " is out of range (" + std::to_string(lo) + ".." + std::to_string(hi) + ")");
  return std::uint32_t(v);
}

void apply_camera(const py::object& camera, RenderSettings& s) {
  if (camera.is_none()) return;
  if (py::isinstance<py::bool_>(camera))
    throw UsageError("camera", "must be None, a camera index or a dict (index, eye, target, up, fov)");
  if (py::isinstance<py::int_>(camera)) {
    const long long index = camera.cast<long long>();
    if (index < -1 || index > 0x7fffffffLL)
      throw UsageError("--camera", std::to_string(index) + " is not a camera index (-1: the first, or auto-framed)");
    s.camera = int(index);
    return;
  }
  if (!py::isinstance<py::dict>(camera))
    throw UsageError("camera", "must be None, a camera index or a dict (index, eye, target, up, fov)");
  const py::dict d = camera.cast<py::dict>();
  for (const auto& [key, value] : d) {
    const std::string k = py::str(key);
    if (k != "index" && k != "eye" && k != "target" && k != "up" && k != "fov")
      throw UsageError("camera", "unknown key '" + k + "' (index, eye, target, up, fov)");
  }
  if (d.contains("index")) apply_camera(d["index"], s);
  const bool eye = d.contains("eye"), target = d.contains("target");
  if (eye != target) throw UsageError("--look-at", "give the eye and the target together");
  if (eye) {
    s.view.look_at = true;
    s.view.eye = to_vec3(d["eye"], "--look-at", "eye");
    s.view.target = to_vec3(d["target"], "--look-at", "target");
    if (d.contains("up")) s.view.up = to_vec3(d["up"], "--look-at", "up");
  } else if (d.contains("up")) {
    throw UsageError("--look-at", "up needs the eye and the target");
  }
  if (d.contains("fov")) {
    try {
      s.view.fov_deg = d["fov"].cast<float>();
    } catch (const py::cast_error&) {
      throw UsageError("--fov", "must be a number of degrees (0 < fov < 180)");
    }
  }
  validate(s.view);  // the CLI's --look-at and --fov checks (finite, eye != target, up, range)
}

glm::vec3 to_color(const py::object& value, const char* flag) {
  if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) return glm::vec3(value.cast<float>());
  if (py::isinstance<py::str>(value)) return app::parse_color(value.cast<std::string>(), flag);  // "R,G,B" as the CLI takes it
  return to_vec3(value, flag, flag);
}

std::vector<std::string> to_names(const py::object& value, const char* flag) {
  std::vector<std::string> out;
  if (value.is_none()) return out;
  if (py::isinstance<py::str>(value)) {
    const std::string text = value.cast<std::string>();
    std::size_t at = 0;
    while (!text.empty() && at <= text.size()) {
      const std::size_t comma = text.find(',', at);
      out.push_back(text.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
    return out;
  }
  try {
    return value.cast<std::vector<std::string>>();
  } catch (const py::cast_error&) {
    throw UsageError(flag, "must be a list of names or a comma-separated string");
  }
}

std::string to_device_list(const py::object& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  std::string list;
  for (const auto& item : to_names(value, "--backend")) list += (list.empty() ? "" : ",") + item;
  return list;
}

std::optional<std::string> to_box(const py::object& value, const char* flag) {
  if (value.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (!py::isinstance<py::sequence>(value))
    throw UsageError(flag, "must be four numbers or raio render's comma-separated text");
  std::string text;
  for (const auto& item : value.cast<py::sequence>()) text += (text.empty() ? "" : ",") + std::string(py::str(item));
  return text;
}

py::array display_array(Rendered& r) { return plane(r.display, r.height, r.width, 3); }

py::dict to_arrays(Rendered& r, const std::vector<std::string>& aov) {
  py::dict out;
  out["beauty"] = plane(r.beauty, r.height, r.width, 3);
  for (const auto& name : aov) {
    if (out.contains(name)) continue;
    if (name == "depth") out["depth"] = plane(r.depth, r.height, r.width, 1);
    if (name == "z") out["z"] = plane(r.z, r.height, r.width, 1);
    if (name == "alpha") out["alpha"] = plane(r.alpha, r.height, r.width, 1);
    if (name == "normal") out["normal"] = plane(r.normal, r.height, r.width, 3);
    if (name == "albedo") out["albedo"] = plane(r.albedo, r.height, r.width, 3);
    if (name == "primid") out["primid"] = plane(r.primid, r.height, r.width, 1);
  }
  return out;
}

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(to_python(v));
      return l;
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return d;
    }
    default: return py::none();  // binary, discarded: stats_json makes neither
  }
}

}  // namespace raio::python
