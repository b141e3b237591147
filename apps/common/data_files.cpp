#include "data_files.h"

#include <cstdlib>
#include <system_error>

#include "engine/error.h"

namespace raio::app {
namespace fs = std::filesystem;

fs::path data_dir() {
  if (const char* d = std::getenv("RAIO_DATA_DIR"); d && *d) return d;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return fs::path(RAIO_DATA_RELATIVE);
  return (exe.parent_path() / RAIO_DATA_RELATIVE).lexically_normal();
}

fs::path data_file(const std::string& name, const std::string& flag) {
  const fs::path p = data_dir() / name;
  if (!fs::exists(p))
    throw Error(flag, "cannot find " + p.string() +
                      " (raio's data files lie in <executable's folder>/" RAIO_DATA_RELATIVE "; RAIO_DATA_DIR overrides)");
  return p;
}

}  // namespace raio::app
