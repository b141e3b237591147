// raio: the command-line front end. Library code throws raio::Error; only here is it printed,
// as one line, with a non-zero exit.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "engine/error.h"
#include "info_command.h"
#include "profile_command.h"
#include "raio_git_revision.h"
#include "render_command.h"

int main(int argc, char** argv) {
  CLI::App app{"Raio: a hybrid stream ray tracer (Vulkan compute and multithreaded CPU)", "raio"};
  // The revision is part of the version: raio-farm compares this line between client and workers.
  app.set_version_flag("--version", std::string("raio ") + RAIO_VERSION + " (git " + RAIO_GIT_REVISION + ")");
  app.require_subcommand(1);
  raio::app::add_render_command(app);
  raio::app::add_info_command(app);
  raio::app::add_profile_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const raio::Error& e) {
    std::fprintf(stderr, "raio: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "raio: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raio: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
