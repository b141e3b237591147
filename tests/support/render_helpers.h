// Small conveniences shared by tests: render a scene on a backend, run the raio binary.
#pragma once
#include <filesystem>
#include <string>

#include "engine/backend.h"
#include "engine/renderer.h"
#include "engine/scene.h"

namespace raio::test {

// Renders with a fresh job; loads the scene into the backend first.
RenderResult render_with(const Scene& scene, Backend& backend, const RenderSettings& settings);

// A fresh, empty temporary folder for one test.
std::filesystem::path temp_dir(const std::string& name);

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout and stderr, together
};
// Runs a shell command line, stderr folded into stdout.
CommandResult run_command(const std::string& command);
// Runs `raio <args>` (the built binary) through the shell.
CommandResult run_raio(const std::string& args);
// How many lines a command printed: the "one line per error" contract counts them.
int line_count(const std::string& out);

}  // namespace raio::test
