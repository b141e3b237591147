// The --stats JSON record of a render (same shape for every backend).
#pragma once
#include <nlohmann/json.hpp>

#include "renderer.h"

namespace raio {
nlohmann::json stats_json(const RenderJob& job, const RenderResult& result);
}
