// raio's data files (the chart script) are found beside the running executable, never through
// a path baked in at compile time: an installed raio finds them in <prefix>/share/raio and a
// build tree mirrors that layout (build/apps/share/raio), so a moved or installed binary keeps
// working. RAIO_DATA_DIR overrides the folder.
#pragma once
#include <filesystem>
#include <string>

namespace raio::app {

// The folder data files are looked for in.
std::filesystem::path data_dir();

// data_dir() / name; throws raio::Error(where = flag) naming the path when it is missing.
std::filesystem::path data_file(const std::string& name, const std::string& flag);

}  // namespace raio::app
