// raio profile: per-stage timings on every backend, the paper's F5-F9 suite, speed against
// accuracy and stability where intersection methods fail (docs/profile.md).
#pragma once
#include <CLI/CLI.hpp>

namespace raio::app {
void add_profile_command(CLI::App& app);
}
