// Every Khronos sample model in ../shared/assets/gltf (each with its licence there; none is
// copied into the repository) loads with only the warnings docs/materials.md documents, and
// renders on the CPU and on lavapipe with the cross-backend agreement printed and checked.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "engine/gltf_loader.h"
#include "support/cross_backend.h"

using namespace raio;
namespace fs = std::filesystem;

namespace {

fs::path assets_dir() {
  if (const char* env = std::getenv("RAIO_ASSETS")) return env;
  for (const char* rel : {"/../shared/assets/gltf", "/../../shared/assets/gltf", "/../../../shared/assets/gltf"}) {
    const fs::path p = fs::path(RAIO_SOURCE_DIR + std::string(rel));
    if (fs::is_directory(p)) return fs::canonical(p);
  }
  return {};
}

std::vector<fs::path> sample_files() {
  std::vector<fs::path> out;
  const fs::path dir = assets_dir();
  if (dir.empty()) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && (e.path().extension() == ".gltf" || e.path().extension() == ".glb")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// The warnings a sample model may give (docs/materials.md "What is not supported").
bool documented(const std::string& w) {
  static const std::regex ok("^(\\d+ skin\\(s\\) on \\d+ node\\(s\\): skinning is not supported.*"
                             "|\\d+ animation\\(s\\): not supported.*"
                             "|\\d+ primitive\\(s\\) with morph targets: not supported.*)$");
  return std::regex_match(w, ok);
}

}  // namespace

TEST(SampleAssets, EveryModelLoadsAndBothBackendsAgree) {
  const std::vector<fs::path> files = sample_files();
  if (files.empty()) GTEST_SKIP() << "no ../shared/assets/gltf beside the source tree (set RAIO_ASSETS)";
  std::printf("%zu sample models in %s\n", files.size(), assets_dir().c_str());
  for (const fs::path& f : files) {
    SCOPED_TRACE(f.string());
    const Scene scene = load_gltf_file(f);
    for (const auto& w : scene.warnings) {
      std::printf("  %s: warning: %s\n", f.filename().c_str(), w.c_str());
      EXPECT_TRUE(documented(w)) << w;
    }
    RenderSettings s;
    s.width = 64;
    s.height = 64;
    s.aov = true;
    s.ambient = glm::vec3(0.1f);
    test::expect_backends_agree(f.filename().string(), scene, s);
  }
}
