#pragma once
#include <CLI/CLI.hpp>

namespace raio::app {
// Registers `raio render`; the callback runs the render and throws raio::Error on bad input.
void add_render_command(CLI::App& app);
}
