// --crop X0,Y0,X1,Y1 (pixel bounds, half-open) and --crop-window FX0,FX1,FY0,FY1 (pbrt's
// normalised form): the part of the full frame `raio render` renders, with the full frame's
// camera, so that pieces pasted together are the full render bit for bit (raio-farm's tiles).
#pragma once
#include <cstdint>
#include <string>

#include "engine/pixel_rect.h"

namespace raio::app {

// Throws raio::Error("--crop", ...) for text that is not four integers, a reversed or empty
// box, or one that leaves the width x height image.
PixelRect parse_crop(const std::string& text, std::uint32_t width, std::uint32_t height);

// pbrt's rule: pixels ceil(W * fx0) .. ceil(W * fx1) (in float, as pbrt computes it), the same
// for y. Throws raio::Error("--crop-window", ...) for values outside [0, 1], reversed bounds
// or a window that holds no pixel of the image.
PixelRect parse_crop_window(const std::string& text, std::uint32_t width, std::uint32_t height);

}  // namespace raio::app
