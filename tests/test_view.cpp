// raio-view as issue 6 asks: the scripted preview's screenshot after N frames against
// `raio render --spp N` of the same camera (the independent oracle: the batch renderer), on
// both backends, with Vulkan validation on (any message fails the run); the headless error;
// config files (a bad line names file:line, a good one sets the resolution); raio render's
// look options (issue 11: background, environment, ambient env, exposure, tone mapping) on the
// command line and in the config file, against raio render's files with the same options. The window runs
// under its own xvfb-run; every command has a timeout so a stuck window cannot hang the suite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imageio.h>

#include "cpu/cpu_backend.h"
#include "engine/image_io.h"
#include "scenes/scene_source.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;

namespace {

const std::string kView = RAIO_BINARY_DIR "/apps/raio-view/raio-view";

using Cmd = raio::test::CommandResult;
using raio::test::line_count;
Cmd sh(const std::string& cmd) { return raio::test::run_command(cmd); }

// 24-bit depth: lavapipe offers no surface format on a 16-bit Xvfb screen. The X authority file
// is ours (-f): without it xvfb-run makes a folder of its own, and its clean-up `rm -r` of that
// folder failed for about one run in four when raio-view exited at once (exit 5, "problem while
// cleaning up temporary directory"), hiding raio-view's own status and adding a line.
Cmd view_in_xvfb(const std::string& args) {
  return sh("{ a=$(mktemp -d) && timeout 240 xvfb-run -a -f \"$a/Xauthority\" -s '-screen 0 1280x1024x24' " + kView +
            " " + args + "; rc=$?; rm -rf \"$a\"; exit $rc; }");
}

// The cross-backend test's tolerance (tests/test_vulkan_cross_backend.cpp), here on the
// 8-bit sRGB values both PNGs hold: RMSE <= 2e-3 of the peak, <= 0.1% of pixels off by more
// than 1e-3 of the peak. The preview accumulates the same samples in the same order, so the
// expected difference is exactly zero; the test prints what it measured.
void expect_same_image(const fs::path& got, const fs::path& want) {
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<float> a = raio::read_image_rgb(got, wa, ha);
  const std::vector<float> b = raio::read_image_rgb(want, wb, hb);
  ASSERT_EQ(wa, wb);
  ASSERT_EQ(ha, hb);
  ASSERT_EQ(a.size(), b.size());
  double peak = 1e-6, sum2 = 0, max_diff = 0;
  for (float v : b) peak = std::max(peak, double(v));
  std::size_t off = 0;
  for (std::size_t i = 0; i < a.size(); i += 3) {
    double px = 0;
    for (int k = 0; k < 3; ++k) {
      const double d = std::abs(double(a[i + std::size_t(k)]) - double(b[i + std::size_t(k)]));
      px = std::max(px, d);
      sum2 += d * d;
    }
    max_diff = std::max(max_diff, px);
    off += px > 1e-3 * peak;
  }
  const std::size_t n = a.size() / 3;
  const double rmse = std::sqrt(sum2 / double(a.size()));
  std::printf("%s vs %s: max abs diff %.3g, RMSE %.3g (peak %.3g), pixels off %zu of %zu\n", got.filename().c_str(),
              want.filename().c_str(), max_diff, rmse, peak, off, n);
  EXPECT_LE(rmse, 2e-3 * peak);
  EXPECT_LE(double(off), 1e-3 * double(n));
}

void screenshot_matches_render(const std::string& backend) {
  const fs::path dir = raio::test::temp_dir("view-" + backend);
  const fs::path shot = dir / "view.png", want = dir / "render.png";
  // 4 frames = 4 samples; the camera is the scene's own, untouched.
  const std::string size = "--width 96 --height 72";
  Cmd v = view_in_xvfb("paper:f9 --backend " + backend + " " + size + " --frames 4 --screenshot " + shot.string() +
                       " --validation");
  ASSERT_EQ(v.exit_code, 0) << v.out;
  EXPECT_NE(v.out.find("4 spp"), std::string::npos) << v.out;
  // The viewer compared the swapchain image it presented with the bytes it uploaded.
  EXPECT_NE(v.out.find("swapchain: identical"), std::string::npos) << v.out;
  std::printf("%s", v.out.c_str());
  const auto r = raio::test::run_raio("render paper:f9 --backend cpu " + size + " --spp 4 -q -o " + want.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_image(shot, want);
}

}  // namespace

TEST(View, ScreenshotMatchesRenderCpu) { screenshot_matches_render("cpu"); }

TEST(View, ScreenshotMatchesRenderVulkan) { screenshot_matches_render("vulkan"); }

// Both devices at once through the renderer's scheduler: after N frames the preview's image is
// `raio render --spp N` bit for bit (EXR floats compared exactly), each device's share is
// reported, and the Vulkan device renders on the presenter's context (one device, one queue).
TEST(View, HybridPreviewIsTheRenderBitForBit) {
  const fs::path dir = raio::test::temp_dir("view-hybrid");
  const fs::path shot = dir / "view.exr", want = dir / "render.exr";
  const std::string size = "--width 128 --height 96";
  Cmd v = view_in_xvfb("paper:f9 --backend cpu,vulkan --threads 1 " + size + " --frames 5 --screenshot " +
                       shot.string() + " --validation");
  ASSERT_EQ(v.exit_code, 0) << v.out;
  std::printf("%s", v.out.c_str());
  EXPECT_NE(v.out.find("paper:f9 on cpu+vulkan:0"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("last sample's shares: cpu "), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("presenting and rendering on one Vulkan device"), std::string::npos) << v.out;
  const auto r = raio::test::run_raio("render paper:f9 --backend cpu " + size + " --spp 5 -q -o " + want.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<float> a = raio::read_image_rgb(shot, wa, ha), b = raio::read_image_rgb(want, wb, hb);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), [](float x, float y) { return std::memcmp(&x, &y, 4) == 0; }));
}

// Tab cycles cpu -> vulkan -> cpu,vulkan -> cpu.
TEST(View, TabCyclesCpuVulkanBoth) {
  const fs::path dir = raio::test::temp_dir("view-tab");
  const fs::path shot = dir / "view.png";
  for (const auto& [keys, devices] : std::vector<std::pair<std::string, std::string>>{
           {"0:TAB", "vulkan:0"}, {"0:TAB,0:TAB", "cpu+vulkan:0"}, {"0:TAB,0:TAB,1:TAB", "cpu ("}}) {
    Cmd v = view_in_xvfb("paper:f8 --backend cpu --width 64 --height 48 --frames 2 --keys " + keys + " --screenshot " +
                         shot.string());
    ASSERT_EQ(v.exit_code, 0) << v.out;
    EXPECT_NE(v.out.find("paper:f8 on " + devices), std::string::npos) << keys << "\n" << v.out;
  }
}

// Keys act live: Tab switches cpu -> vulkan, F8 loads paper:f8, '-' takes one bounce off;
// pressed before the first sample, the result must be `raio render paper:f8 --depth 3`.
TEST(View, ScriptedKeysSwitchBackendSceneAndDepth) {
  const fs::path dir = raio::test::temp_dir("view-keys");
  const fs::path shot = dir / "view.png", want = dir / "render.png";
  Cmd v = view_in_xvfb("paper:f9 --backend cpu --width 80 --height 64 --frames 3 --keys 0:TAB,0:F8,0:MINUS --screenshot " +
                       shot.string() + " --validation");
  ASSERT_EQ(v.exit_code, 0) << v.out;
  EXPECT_NE(v.out.find("paper:f8 on vulkan"), std::string::npos) << v.out;
  // Neither paper scene has a mirror, so the depth shows only in the summary, not the image.
  EXPECT_NE(v.out.find("depth 3,"), std::string::npos) << v.out;
  const auto r = raio::test::run_raio("render paper:f8 --backend cpu --width 80 --height 64 --spp 3 --depth 3 -q -o " +
                                      want.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_image(shot, want);
}

// F7 shows the paper's ray-direction frame; the oracle is the renderer run in-process with
// RenderSettings.kind = ray_direction (raio render has no flag for the paper's tests).
TEST(View, F7ShowsRayDirections) {
  const fs::path dir = raio::test::temp_dir("view-f7");
  const fs::path shot = dir / "view.png", want = dir / "render.png";
  Cmd v = view_in_xvfb("paper:f9 --backend cpu --width 64 --height 48 --frames 1 --keys 0:F7 --screenshot " +
                       shot.string());
  ASSERT_EQ(v.exit_code, 0) << v.out;
  raio::RenderSettings s;
  s.width = 64;
  s.height = 48;
  s.kind = raio::FrameKind::ray_direction;
  auto cpu = raio::cpu::make_cpu_backend(1);
  raio::write_image(want, raio::test::render_with(raio::load_scene_spec("paper:f9"), *cpu, s), {});
  expect_same_image(shot, want);
}

TEST(View, NoDisplayIsOneLineError) {
  const fs::path dir = raio::test::temp_dir("view-headless");
  const fs::path shot = dir / "x.png";
  Cmd r = sh("env -u DISPLAY -u WAYLAND_DISPLAY timeout 60 " + kView + " paper:f9 --frames 1 --screenshot " +
             shot.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.exit_code, 124) << "crashed or hung";
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  EXPECT_EQ(r.out.rfind("raio-view: error: no display", 0), 0u) << r.out;
  EXPECT_FALSE(fs::exists(shot));
}

TEST(View, BadConfigNamesTheLine) {
  const fs::path dir = raio::test::temp_dir("view-config");
  struct Bad {
    const char* text;
    int line;
    const char* what;
  };
  const Bad cases[] = {
      {"# resolution\nwidth = 320\nheight = tall\n", 3, "'tall' is not a whole number"},
      {"width = 320\n\nwidht = 200\n", 3, "unknown setting 'widht'"},
      {"key.quit = ESCAPE\nkey.reset = NOPE\n", 2, "unknown key name 'NOPE'"},
      {"screenshot = a.png\nspp 16\n", 2, "expected 'setting = value'"},
      {"spp = 0\n", 1, "'0' is not a whole number in 1..1048576"},
      // What CLI11's reader would take or skip silently: an INI section, a line under 3 characters.
      {"width = 320\n[view]\nheight = 200\n", 2, "expected 'setting = value', got '[view]'"},
      {"spp = 4\nx\n", 2, "expected 'setting = value', got 'x'"},
      // Look options: the command line's own message after the line.
      {"width = 80\ntonemap = filmic\n", 2, "--tonemap: unknown tone mapping 'filmic' (clamp, pbr-neutral, agx)"},
      {"background = red\n", 1, "--background: 'red' is not a number or R,G,B"},
      {"exposure = 100\n", 1, "--exposure: must be a finite number of stops in [-64, 64]"},
      {"exposure = bright\n", 1, "'bright' is not a number"},
      {"environment_scale = -2\n", 1, "--environment-scale: must be a finite number >= 0"},
  };
  int i = 0;
  for (const Bad& c : cases) {
    const fs::path cfg = dir / ("bad" + std::to_string(++i) + ".cfg");
    std::ofstream(cfg) << c.text;
    // No display needed: the file is read before the window is opened.
    Cmd r = sh("env -u DISPLAY -u WAYLAND_DISPLAY timeout 60 " + kView + " --config " + cfg.string());
    EXPECT_NE(r.exit_code, 0) << c.text;
    EXPECT_LT(r.exit_code, 124) << "crashed or hung";
    EXPECT_EQ(line_count(r.out), 1) << r.out;
    const std::string where = cfg.string() + ":" + std::to_string(c.line) + ": ";
    EXPECT_NE(r.out.find("raio-view: error: " + where + c.what), std::string::npos) << r.out;
  }
  Cmd missing = sh("timeout 60 " + kView + " --config " + (dir / "none.cfg").string());
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.out.find("none.cfg: cannot read"), std::string::npos) << missing.out;
}

TEST(View, ConfigSetsResolution) {
  const fs::path dir = raio::test::temp_dir("view-config-good");
  const fs::path cfg = dir / "view.cfg", shot = dir / "shot.png";
  std::ofstream(cfg) << "# a small window\nwidth = 80   # pixels\nheight = 50\nkey.screenshot = F12\n";
  Cmd v = view_in_xvfb("paper:f8 --backend cpu --config " + cfg.string() + " --frames 1 --screenshot " + shot.string());
  ASSERT_EQ(v.exit_code, 0) << v.out;
  int w = 0, h = 0;
  raio::read_image_rgb(shot, w, h);
  EXPECT_EQ(w, 80);
  EXPECT_EQ(h, 50);
}

namespace {

// Exactly the same floats (both files decoded by OIIO: EXR radiance, or PNG codes / 255).
bool same_pixels(const fs::path& a, const fs::path& b) {
  int wa = 0, ha = 0, wb = 0, hb = 0;
  const std::vector<float> x = raio::read_image_rgb(a, wa, ha), y = raio::read_image_rgb(b, wb, hb);
  return wa == wb && ha == hb && x.size() == y.size() &&
         std::equal(x.begin(), x.end(), y.begin(), [](float p, float q) { return std::memcmp(&p, &q, 4) == 0; });
}

// An equirectangular environment whose texels vary in both directions, bright enough
// (peaks of 4) that exposure and tone mapping change its 8-bit codes.
fs::path environment_exr(const fs::path& dir) {
  const int w = 64, h = 32;
  std::vector<float> px(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) px[(std::size_t(y) * w + x) * 3 + c] = 0.4f * float((x * 7 + y * 3 + c * 5) % 11);
  const fs::path path = dir / "env.exr";
  auto out = OIIO::ImageOutput::create(path.string());
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  EXPECT_TRUE(out && out->open(path.string(), spec) && out->write_image(OIIO::TypeDesc::FLOAT, px.data()) && out->close());
  return path;
}

// The preview's screenshot after 3 frames with `view_look` (default: `look`) and `raio render
// --spp 3` with `look` (both PNG or both EXR, by `ext`), the same pixels bit for bit.
void expect_preview_is_render(const fs::path& dir, const std::string& tag, const std::string& backend,
                              const std::string& look, const std::string& ext, const std::string& view_look = "") {
  const fs::path shot = dir / (tag + "-view" + ext), want = dir / (tag + "-render" + ext);
  const std::string size = "--width 72 --height 54 ";
  const std::string validation = backend == "cpu" ? "" : " --validation";
  Cmd v = view_in_xvfb("paper:f9 --backend " + backend + " " + size + (view_look.empty() ? look : view_look) +
                       " --frames 3 --screenshot " +
                       shot.string() + validation);
  ASSERT_EQ(v.exit_code, 0) << v.out;
  const auto r = raio::test::run_raio("render paper:f9 --backend cpu " + size + look + " --spp 3 -q -o " + want.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  expect_same_image(shot, want);
  EXPECT_TRUE(same_pixels(shot, want)) << tag << ": " << look;
}

}  // namespace

// --background: the preview is raio render's image, and every pixel whose three samples all
// miss holds exactly the colour (0.25 is a power of two: the mean of three is exact).
TEST(View, BackgroundIsRenderBitForBit) {
  const fs::path dir = raio::test::temp_dir("view-background");
  const std::string look = "--background 0.25,0.5,1 ";
  expect_preview_is_render(dir, "bg", "cpu", look, ".exr");
  int w = 0, h = 0;
  const std::vector<float> px = raio::read_image_rgb(dir / "bg-view.exr", w, h);
  std::size_t sky = 0;
  for (std::size_t i = 0; i < px.size(); i += 3) sky += px[i] == 0.25f && px[i + 1] == 0.5f && px[i + 2] == 1.0f;
  std::printf("%zu of %d pixels show the background exactly\n", sky, w * h);
  // paper:f9's camera sees the background around the scene in a third of its pixels.
  EXPECT_GT(double(sky), 0.2 * w * h);
  expect_preview_is_render(dir, "bg-vk", "vulkan", look, ".png");
}

// An environment (rotated, scaled, lighting the ambient term) under each tone mapping and an
// exposure: PNG screenshots are raio render's PNGs, byte for byte; EXR stays linear (the
// same file whatever the tone mapping); and the tone mapping changed the 8-bit image.
TEST(View, EnvironmentExposureAndTonemapAreRenders) {
  const fs::path dir = raio::test::temp_dir("view-tonemap");
  const std::string env = "--environment " + environment_exr(dir).string() +
                          " --environment-rotation 30 --environment-scale 1.5 --ambient env ";
  for (const std::string tonemap : {"clamp", "pbr-neutral", "agx"})
    expect_preview_is_render(dir, tonemap, "cpu", env + "--exposure 1 --tonemap " + tonemap + " ", ".png");
  EXPECT_FALSE(same_pixels(dir / "clamp-view.png", dir / "pbr-neutral-view.png"));
  EXPECT_FALSE(same_pixels(dir / "pbr-neutral-view.png", dir / "agx-view.png"));
  expect_preview_is_render(dir, "linear", "vulkan", env + "--exposure 1 --tonemap agx ", ".exr");
  const auto r = raio::test::run_raio("render paper:f9 --backend cpu --width 72 --height 54 " + env +
                                      "--spp 3 -q -o " + (dir / "untouched.exr").string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(same_pixels(dir / "linear-view.exr", dir / "untouched.exr"));
}

// The same options in the config file (under their flag names); the command line wins.
TEST(View, ConfigLookOptionsAreTheFlags) {
  const fs::path dir = raio::test::temp_dir("view-config-look");
  const fs::path env = environment_exr(dir), cfg = dir / "look.cfg";
  std::ofstream(cfg) << "background = 0.1,0.2,0.3\nenvironment = " << env.string()
                     << "\nenvironment_rotation = -45\nenvironment-scale = 0.5\nambient = env\nexposure = 0.5\n"
                        "tonemap = agx\n";
  const std::string flags = "--background 0.1,0.2,0.3 --environment " + env.string() +
                            " --environment-rotation -45 --environment-scale 0.5 --ambient env --exposure 0.5 ";
  expect_preview_is_render(dir, "config", "cpu", flags + "--tonemap agx ", ".png", "--config " + cfg.string());
  expect_preview_is_render(dir, "override", "cpu", flags + "--tonemap pbr-neutral ", ".png",
                           "--config " + cfg.string() + " --tonemap pbr-neutral");
}

// Bad look options: raio render's one line and exit status. A missing file or a bad colour
// fails before the display is looked for; a file that is no image, when the scene loads.
TEST(View, BadLookOptionsAreRenderErrors) {
  const fs::path dir = raio::test::temp_dir("view-bad-look");
  const fs::path shot = dir / "x.png", junk = dir / "junk.exr";
  std::ofstream(junk) << "not an image";
  struct Bad {
    std::string args;
    int code;
  };
  const Bad headless[] = {
      {"--environment " + (dir / "none.exr").string(), 1},
      {"--background 1,2", 2},
      {"--background red", 2},
      {"--ambient env", 2},
      {"--exposure 100", 2},
      {"--tonemap filmic", 2},
      {"--environment-scale -1", 2},
  };
  auto render_line = [&](const std::string& args) {
    const auto r = raio::test::run_raio("render paper:f9 " + args + " -o " + (dir / "r.png").string());
    EXPECT_EQ(line_count(r.out), 1) << r.out;
    return std::make_pair(r.exit_code, r.out.substr(r.out.find(": error: ")));
  };
  for (const Bad& b : headless) {
    Cmd v = sh("env -u DISPLAY -u WAYLAND_DISPLAY timeout 60 " + kView + " paper:f9 " + b.args +
               " --frames 1 --screenshot " + shot.string());
    EXPECT_EQ(v.exit_code, b.code) << b.args << "\n" << v.out;
    EXPECT_EQ(line_count(v.out), 1) << v.out;
    const auto [code, line] = render_line(b.args);
    EXPECT_EQ(code, b.code) << b.args;
    EXPECT_EQ(v.out.rfind("raio-view" + line, 0), 0u) << v.out << " vs " << line;
  }
  Cmd v = view_in_xvfb("paper:f9 --backend cpu --environment " + junk.string() + " --frames 1 --screenshot " + shot.string());
  EXPECT_EQ(v.exit_code, 1) << v.out;
  EXPECT_EQ(line_count(v.out), 1) << v.out;
  const auto [code, line] = render_line("--environment " + junk.string());
  EXPECT_EQ(code, 1);
  EXPECT_NE(line.find(junk.string()), std::string::npos) << line;
  EXPECT_EQ(v.out.rfind("raio-view" + line, 0), 0u) << v.out << " vs " << line;
  EXPECT_FALSE(fs::exists(shot));
}
