// Procedural scenes named by a spec, for scale tests and benchmarks: "gen:sphere:N" is a
// displaced, tessellated sphere of about N triangles over a ground quad, with one camera and
// one point light; "gen:terrain:N" is a ridged heightfield of about N triangles lit by two
// point lights, one high and one low and grazing. Deterministic: the same spec gives the same
// triangles on every machine.
#pragma once
#include <cstdint>
#include <string_view>

#include "engine/scene.h"

namespace raio {

inline constexpr std::uint64_t kMaxGeneratedTriangles = 50'000'000;

bool is_generated_scene(std::string_view spec);  // starts with "gen:"
// Throws raio::Error naming the spec for an unknown shape, a malformed or absurd count.
Scene generate_scene(std::string_view spec);

}  // namespace raio
