// What rays that miss the scene see, set up for one render: --background, or --environment
// loaded into the scene's texture pool (with its mip chain, for the ray cone's level of
// detail), rotated and scaled; --ambient env takes the environment's mean radiance.
#pragma once
#include "prepared_scene.h"
#include "render_settings.h"

namespace raio {

// Fills p.sky and p.has_sky; may append the environment to p.textures. Returns the mean
// radiance of the environment over the sphere (0 without one). Throws raio::Error naming the
// file when the environment cannot be read.
glm::vec3 setup_sky(PreparedScene& p, const RenderSettings& settings);

// Mean of an equirectangular image over the sphere (rows weighted by their solid angle).
glm::vec3 environment_mean(std::uint32_t width, std::uint32_t height, const std::vector<float>& rgb);

}  // namespace raio
