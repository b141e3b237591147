// raio: the command-line front end. Library code throws raio::Error; only here (run_cli) is it
// printed, as one line, with exit status 2 for usage errors and 1 for the rest.
#include <CLI/CLI.hpp>

#include "cli_main.h"
#include "completion.h"
#include "info_command.h"
#include "profile_command.h"
#include "render_command.h"
#include "version_text.h"

int main(int argc, char** argv) {
  CLI::App app{"Raio: a hybrid stream ray tracer (Vulkan compute and multithreaded CPU)", "raio"};
  app.set_version_flag("--version", [] { return raio::app::version_text("raio"); },
                       "Print the version, git revision, build, SIMD path and Vulkan loader/driver versions");
  app.require_subcommand(1);
  raio::app::add_render_command(app);
  raio::app::add_info_command(app);
  raio::app::add_profile_command(app);
  raio::app::add_completion(app);
  return raio::app::run_cli(app, argc, argv);
}
