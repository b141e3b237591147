#include "render_helpers.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>

namespace raio::test {

RenderResult render_with(const Scene& scene, Backend& backend, const RenderSettings& settings) {
  RenderJob job = make_render_job(scene, settings);
  backend.load_scene(job.prepared);
  return render_frame(job, backend);
}

// The process id keeps two test runs at once (two checkouts, ctest -j) out of each other's files.
std::filesystem::path temp_dir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("raio-test-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CommandResult run_raio(const std::string& args) { return run_command(std::string(RAIO_EXE) + " " + args); }

int line_count(const std::string& out) { return int(std::count(out.begin(), out.end(), '\n')); }

CommandResult run_command(const std::string& command) {
  CommandResult r;
  const std::string cmd = command + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

}  // namespace raio::test
