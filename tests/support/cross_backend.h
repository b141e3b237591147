// The cross-backend check every Vulkan test uses: render one scene on the CPU and on Vulkan
// (validation on) and require the same primary hits and the same image within tolerance.
//
// Tolerance, and why: both backends run the same shared formulas with the same rounding
// (the CPU is built with -ffp-contract=off; the Vulkan host marks every float operation
// NoContraction and bindings.glsl swaps the approximate built-ins for GLM's formulas), so on
// lavapipe the images measured bit-identical (max abs diff 0). A GPU may still round pow() or
// sqrt() differently, which can flip a discrete decision (a shadow ray grazing an edge, a ray
// through a coplanar pair) and change that one pixel by a light's contribution. So: RMSE over
// all channels <= 2e-3 of the image's peak, and at most 0.1% of pixels differing by more than
// 1e-3 of the peak; primitive-id AOV equal on >= 99.99% of pixels.
#pragma once
#include <string>

#include "engine/render_settings.h"
#include "engine/scene.h"

namespace raio::test {
// Fails the calling test (gtest EXPECTs) on disagreement, any validation message, or no device.
void expect_backends_agree(const std::string& label, const Scene& scene, const RenderSettings& settings);
}  // namespace raio::test
