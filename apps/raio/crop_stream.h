// `raio render --crops-from-stdin`: one process that loads the scene once and then renders
// crop after crop of the same frame, for raio-farm's resident workers (a 1M-triangle scene
// costs about a second to load and build, far more than a small tile takes to render).
//
// Protocol, one line each way per crop: raio-farm writes "X0,Y0,X1,Y1 OUTPUT" (--crop's form,
// then the image path, which may hold spaces); raio answers a JSON object on stdout:
// {"crop": "WxH+X+Y", "output": ..., "render_ms": ..., "write_ms": ...}, or {"error": "..."}
// for a crop that failed (the process stays usable). Before the first line it prints
// {"ready": true, ...} with the scene's load and preparation times. EOF ends the process.
#pragma once
#include <cstdio>
#include <functional>
#include <istream>
#include <string>
#include <vector>

#include "engine/display_transform.h"
#include "engine/image_io.h"
#include "engine/renderer.h"
#include "engine/tile_scheduler.h"

namespace raio::app {

// Each crop is streamed into its file as `raio render --crop` writes it (display-referred
// formats through the display transform, EXR placed in the full frame; --bit-depth and
// --exr-type as options, checked against each output). check_validation: throws when Vulkan validation reported
// messages (--validation).
void serve_crops(RenderJob& job, TileScheduler& devices, const std::vector<std::string>& aovs,
                 const DisplayTransform& display, const std::function<void()>& check_validation, std::istream& in,
                 std::FILE* out, const OutputOptions& options = {});

}  // namespace raio::app
