// `raio render` against an adversary (issue 14): planted symbolic links, signals during the
// write, absurd thread counts, files that used to crash the loader. The contract of bad input
// holds: one line, a non-zero exit below 128, no output and no temporary left.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/image_io.h"
#include "support/gltf_writer.h"
#include "support/render_helpers.h"

extern char** environ;

namespace fs = std::filesystem;
using nlohmann::json;
using raio::test::line_count;
using raio::test::run_raio;

namespace {

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void expect_one_line_failure(const raio::test::CommandResult& r, const std::string& what) {
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_LT(r.exit_code, 128) << "crashed: " << r.out;
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  EXPECT_NE(r.out.find(what), std::string::npos) << "wanted '" << what << "' in: " << r.out;
}

std::string triangle_gltf(const std::string& buffer_uri = "") {
  raio::test::GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  w.add_node({{"mesh", w.add_mesh(json::array({raio::test::GltfWriter::primitive(pos)}))}});
  json d = json::parse(w.gltf_text());
  if (!buffer_uri.empty()) d["buffers"][0]["uri"] = buffer_uri;
  return d.dump();
}

}  // namespace

// Item 4: the probe was opened with O_CREAT | O_TRUNC at a fixed name, through any link there.
TEST(CliHostile, PlantedLinkAtTheProbeNameIsNotFollowed) {
  const auto dir = raio::test::temp_dir("cli-probe-link");
  std::ofstream(dir / "victim") << "precious";
  fs::create_symlink(dir / "victim", dir / ".p.png.probe");
  auto r = run_raio("render paper:f9 --width 16 --height 16 --backend cpu -q -o " + (dir / "p.png").string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(read_text(dir / "victim"), "precious");
  EXPECT_TRUE(fs::is_symlink(dir / ".p.png.probe"));
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir / "p.png")));
  EXPECT_EQ(listing(dir), (std::vector<std::string>{".p.png.probe", "p.png", "victim"}));
}

// Item 5: --stats wrote through "<stats>.tmp", following a link there.
TEST(CliHostile, PlantedLinkAtTheOldStatsTempIsNotFollowed) {
  const auto dir = raio::test::temp_dir("cli-stats-link");
  std::ofstream(dir / "victim") << "precious";
  fs::create_symlink(dir / "victim", dir / "s.json.tmp");
  auto r = run_raio("render paper:f9 --width 16 --height 16 --backend cpu -q -o " + (dir / "p.png").string() +
                    " --stats " + (dir / "s.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(read_text(dir / "victim"), "precious");
  EXPECT_EQ(json::parse(read_text(dir / "s.json"))["width"], 16);
  EXPECT_FALSE(fs::is_symlink(dir / "s.json"));
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"p.png", "s.json", "s.json.tmp", "victim"}));
}

// The same defect as item 5 in `raio profile --json/--csv/--trace` ("<file>.tmp").
TEST(CliHostile, ProfileOutputsDoNotFollowPlantedLinks) {
  const auto dir = raio::test::temp_dir("cli-profile-link");
  std::ofstream(dir / "victim") << "precious";
  fs::create_symlink(dir / "victim", dir / "p.json.tmp");
  auto r = run_raio("profile paper:f8 --backend cpu --threads 1 --runs 1 --warmup 0 --width 8 --height 8 --json " +
                    (dir / "p.json").string());
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(read_text(dir / "victim"), "precious");
  EXPECT_FALSE(fs::is_symlink(dir / "p.json"));
  EXPECT_NO_THROW(json::parse(read_text(dir / "p.json")));
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"p.json", "p.json.tmp", "victim"}));
}

// Item 6: SIGINT during the write left an 88 MB temporary behind. The temporary exists from
// the first band written on; a big frame of one sample with every AOV takes seconds to
// write. Since issue 13 the first SIGINT or SIGTERM stops a render gracefully (and lets the
// write finish: tests/test_cli_interrupt.cpp); the second ends it at once, as SIGHUP does,
// and then nothing may be left.
TEST(CliHostile, SignalsDuringTheWriteRemoveTheTemporary) {
  const auto dir = raio::test::temp_dir("cli-signal");
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(sig);
    const std::string out = (dir / "x.exr").string();
    std::vector<std::string> args = {RAIO_EXE, "render", "paper:f9", "--width", "2048", "--height", "1024",
                                     "--spp", "1", "--aov", "depth,normal,albedo,primid", "--backend", "cpu", "-q", "-o", out};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(::posix_spawn(&pid, RAIO_EXE, nullptr, nullptr, argv.data(), environ), 0);
    bool seen = false;
    const auto t0 = std::chrono::steady_clock::now();
    while (!seen && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
      for (const auto& name : listing(dir)) seen |= name.find(".tmp") != std::string::npos;
      if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_TRUE(seen) << "no temporary image appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // well into the write
    ::kill(pid, sig);
    if (sig != SIGHUP) {
      // Delivered before the second is sent (one pending signal would absorb another), and
      // long before the write ends.
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      ::kill(pid, sig);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "status " << status;
    EXPECT_TRUE(listing(dir).empty()) << listing(dir).front();
  }
}

// Item 7: --threads 70000 rendered, then crashed inside oneTBB at exit.
TEST(CliHostile, ThreadCountsOutOfRangeAreRefused) {
  const auto dir = raio::test::temp_dir("cli-threads");
  for (const char* t : {"70000", "4097", "-1"}) {
    auto r = run_raio(std::string("render paper:f9 --width 16 --height 16 --backend cpu --threads ") + t + " -o " +
                      (dir / "x.png").string());
    expect_one_line_failure(r, "--threads");
    EXPECT_NE(r.out.find("4096"), std::string::npos) << r.out;
    EXPECT_TRUE(listing(dir).empty());
  }
  EXPECT_EQ(run_raio("render paper:f9 --width 16 --height 16 --backend cpu -q --threads 4096 -o " +
                     (dir / "x.png").string()).exit_code, 0);
}

// Item 11: "afile/x.png" with afile a file said "folder does not exist".
TEST(CliHostile, OutputUnderAFileSaysItIsNotAFolder) {
  const auto dir = raio::test::temp_dir("cli-afile");
  std::ofstream(dir / "afile") << "x";
  auto r = run_raio("render paper:f9 --width 16 --height 16 --backend cpu -o " + (dir / "afile" / "x.png").string());
  expect_one_line_failure(r, "is not a folder");
}

// Item 1 from the command line: the segfault (exit 139) is a one-line error.
TEST(CliHostile, DeeplyNestedJsonFailsInOneLine) {
  const auto dir = raio::test::temp_dir("cli-deep");
  std::ofstream(dir / "deep.gltf") << "{\"asset\":{\"version\":\"2.0\"},\"extras\":" << std::string(20000, '[')
                                   << std::string(20000, ']') << "}";
  auto r = run_raio("render " + (dir / "deep.gltf").string() + " --backend cpu -o " + (dir / "x.png").string());
  expect_one_line_failure(r, "deep.gltf");
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

// Item 3 from the command line, with the way out.
TEST(CliHostile, ExternalUrisNeedTheFlag) {
  const auto dir = raio::test::temp_dir("cli-uris");
  fs::create_directories(dir / "asset");
  raio::test::GltfWriter w;
  w.add_vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  raio::test::write_bytes(dir / "shared.bin", w.bytes());
  std::ofstream(dir / "asset" / "s.gltf") << triangle_gltf("../shared.bin");
  const std::string base = "render " + (dir / "asset" / "s.gltf").string() + " --width 16 --height 16 --backend cpu -q -o " +
                           (dir / "x.png").string();
  expect_one_line_failure(run_raio(base), "'../shared.bin'");
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  auto r = run_raio(base + " --allow-external-uris");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(fs::exists(dir / "x.png"));
}

// Item 11: only degenerate triangles: the background and a warning, not "no triangles".
TEST(CliHostile, AllDegenerateSceneRendersTheBackground) {
  const auto dir = raio::test::temp_dir("cli-degenerate");
  raio::test::GltfWriter w;
  int pos = w.add_vec3({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  w.add_node({{"mesh", w.add_mesh(json::array({raio::test::GltfWriter::primitive(pos)}))}});
  raio::test::write_text(dir / "flat.gltf", w.gltf_text());
  for (const char* backend : {"cpu", "vulkan"}) {
    const fs::path out = dir / (std::string(backend) + ".exr");
    auto r = run_raio("render " + (dir / "flat.gltf").string() + " --width 12 --height 10 --aov primid --backend " +
                      backend + (std::string(backend) == "vulkan" ? " --validation" : "") + " -o " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("background"), std::string::npos) << r.out;
    int width = 0, height = 0;
    const std::vector<float> rgb = raio::read_image_rgb(out, width, height);
    EXPECT_EQ(width, 12);
    EXPECT_EQ(height, 10);
    for (float v : rgb) EXPECT_EQ(v, 0.0f);  // nothing to hit: no light reaches the camera
  }
}
