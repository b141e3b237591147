// raio's command line as a user meets it: help and version, a render with its stats, and every
// bad input of issue 2 point 10 giving one error line, a non-zero exit and no output file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/render_helpers.h"

namespace fs = std::filesystem;
using raio::test::line_count;
using raio::test::run_raio;

namespace {
// Runs a bad command and checks the contract: rc != 0, one line naming `what`, no output.
void expect_clean_failure(const std::string& args, const fs::path& output, const std::string& what) {
  auto r = run_raio(args);
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_LT(r.exit_code, 128) << "crashed: " << args;
  EXPECT_EQ(line_count(r.out), 1) << args << "\n" << r.out;
  EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
  EXPECT_FALSE(fs::exists(output)) << args;
  // No temporary left behind either.
  if (fs::is_directory(output.parent_path())) {
    for (const auto& e : fs::directory_iterator(output.parent_path())) {
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    }
  }
}
}  // namespace

TEST(Cli, HelpAndVersion) {
  for (const char* cmd : {"--help", "render --help", "info --help"}) {
    auto r = run_raio(cmd);
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
  auto v = run_raio("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_EQ(v.out.rfind("raio ", 0), 0u);
  EXPECT_NE(run_raio("").exit_code, 0) << "a subcommand is required";
}

TEST(Cli, RenderWritesImageAndStats) {
  auto dir = raio::test::temp_dir("cli-render");
  auto img = dir / "f9.exr";
  auto stats = dir / "f9.json";
  auto r = run_raio("render paper:f9 --width 64 --height 48 --spp 2 --backend cpu --aov depth,primid -o " + img.string() +
                    " --stats " + stats.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(img));
  EXPECT_NE(r.out.find("Mrays/s"), std::string::npos);
  std::ifstream f(stats);
  nlohmann::json j = nlohmann::json::parse(f);
  EXPECT_EQ(j["backend"], "cpu");
  EXPECT_EQ(j["width"], 64);
  EXPECT_EQ(j["height"], 48);
  EXPECT_EQ(j["spp"], 2);
  EXPECT_EQ(j["triangles"], 22);
  EXPECT_EQ(j["rays"]["primary"], 64 * 48 * 2);
  std::vector<std::string> names;
  double sum = 0.0;
  for (const auto& s : j["stages"]) {
    names.push_back(s["name"]);
    EXPECT_GT(s["ms"].get<double>(), 0.0);
    EXPECT_GT(s["items"].get<std::uint64_t>(), 0u);
    sum += s["ms"].get<double>();
  }
  EXPECT_EQ(names, (std::vector<std::string>{"raygen", "intersect", "shade", "occlude"}));
  EXPECT_LE(sum, j["frame_ms"].get<double>() * 1.01);
  EXPECT_EQ(j["stages"][3]["items"], j["rays"]["shadow"]);
}

TEST(Cli, PrintGraph) {
  auto dir = raio::test::temp_dir("cli-graph");
  auto r = run_raio("render paper:f9 --width 8 --height 8 --backend cpu -q --print-graph -o " + (dir / "g.png").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("intersect.0"), std::string::npos);
  EXPECT_NE(r.out.find("barrier RAW hits after intersect.0"), std::string::npos);
}

TEST(Cli, BadInputFailsCleanly) {
  auto dir = raio::test::temp_dir("cli-bad");
  const auto out = dir / "out.png";
  const std::string o = " --backend cpu -o " + out.string();
  expect_clean_failure("render " + (dir / "missing.gltf").string() + o, out, "missing.gltf");
  {
    std::ofstream(dir / "broken.gltf") << "{ \"asset\": {\"version\": \"2.0\"}, \"meshes\": [ ";
    expect_clean_failure("render " + (dir / "broken.gltf").string() + o, out, "broken.gltf");
  }
  {
    std::ofstream(dir / "short.glb") << "glTF\x02";
    expect_clean_failure("render " + (dir / "short.glb").string() + o, out, "short.glb");
  }
  expect_clean_failure("render paper:f9 --width 0" + o, out, "--width");
  expect_clean_failure("render paper:f9 --width 100000" + o, out, "--width");
  expect_clean_failure("render paper:f9 --spp 0" + o, out, "--spp");
  expect_clean_failure("render paper:f9 --camera 5" + o, out, "--camera");
  expect_clean_failure("render paper:nope" + o, out, "paper:nope");
  expect_clean_failure("render paper:f9 --backend warp -o " + out.string(), out, "--backend");
  expect_clean_failure("render paper:f9 --intersect sloppy" + o, out, "--intersect");
  expect_clean_failure("render paper:f9 --backend vulkan --device 7 -o " + out.string(), out, "--device");
  expect_clean_failure("render paper:f9 --backend vulkan --device no-such-gpu -o " + out.string(), out, "no-such-gpu");
  expect_clean_failure("render paper:f9 --backend cpu -o " + (dir / "no/such/dir/x.png").string(),
                       dir / "no/such/dir/x.png", "does not exist");
  expect_clean_failure("render paper:f9 --backend cpu -o " + (dir / "x.bmpx").string(), dir / "x.bmpx", "format");
  expect_clean_failure("render paper:f9 --aov depth" + o, out, "exr");
  fs::create_directories(dir / "ro");
  fs::permissions(dir / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  // Root ignores permission bits; only check when they bite.
  if (::access((dir / "ro").c_str(), W_OK) != 0)
    expect_clean_failure("render paper:f9 --backend cpu -o " + (dir / "ro/x.png").string(), dir / "ro/x.png",
                         "not writable");
  expect_clean_failure("render paper:f9 --backend cpu -o /proc/raio-test.png", "/proc/raio-test.png", "raio");
  // An unwritable stats file fails before the render: no image is left behind either.
  expect_clean_failure("render paper:f9" + o + " --stats /proc/raio-stats.json", out, "raio-stats.json");
}

TEST(Cli, NoVulkanDriver) {
  // A loader that finds no driver: --backend vulkan fails in one line, auto falls back to the CPU.
  auto dir = raio::test::temp_dir("cli-novk");
  const auto out = dir / "out.png";
  ::setenv("VK_DRIVER_FILES", (dir / "no-such-icd.json").c_str(), 1);
  ::setenv("VK_ICD_FILENAMES", (dir / "no-such-icd.json").c_str(), 1);
  expect_clean_failure("render paper:f9 --width 16 --height 16 --backend vulkan -o " + out.string(), out, "vulkan");
  auto r = run_raio("render paper:f9 --width 16 --height 16 --backend auto -o " + out.string());
  ::unsetenv("VK_DRIVER_FILES");
  ::unsetenv("VK_ICD_FILENAMES");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("raio: cpu"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(out));
}
