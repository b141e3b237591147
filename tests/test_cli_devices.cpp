// raio render's device list as a user meets it: every bad --backend item is one error line,
// a non-zero exit and no file; a frame over cpu,vulkan writes the CPU's image byte for byte and
// names each device with its share; a device failing mid-frame (RAIO_INJECT_FAULT) ends the run
// with one warning naming it and the same image; every device failing, one error and no file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "support/render_helpers.h"

namespace fs = std::filesystem;
using raio::test::line_count;
using raio::test::run_command;
using raio::test::run_raio;

namespace {

// The file's channels and every pixel's values, as stored (no conversion). The header's
// other fields differ between two renders of the same pixels: the capture date, and since
// issue 13 the render time and the devices in the metadata.
std::string pixels_of(const fs::path& p) {
  auto in = OIIO::ImageInput::open(p.string());
  if (!in) return "cannot open " + p.string();
  const OIIO::ImageSpec& spec = in->spec();
  std::string out;
  for (const auto& c : spec.channelnames) out += c + ",";
  out += spec.format.c_str();
  std::string px(spec.image_bytes(), '\0');
  if (!in->read_image(0, 0, 0, spec.nchannels, spec.format, px.data())) return "cannot read " + p.string();
  return out + "|" + px;
}

const std::string kFrame = "render paper:f9 --width 96 --height 64 --spp 2 --threads 1 ";

}  // namespace

TEST(CliDevices, EveryBadListItemIsOneLine) {
  const fs::path dir = raio::test::temp_dir("cli-devices-bad");
  const fs::path out = dir / "x.png";
  const std::pair<std::string, std::string> cases[] = {
      {"vulkan:7", "'vulkan:7': no Vulkan device 7"},  // there is one device here
      {"cpu,cpu", "names the cpu twice"},
      {"cpu,", "empty item"},
      {",vulkan", "empty item"},
      {"cpu,,vulkan", "empty item"},
      {"''", "no device given"},
      {"vulkan,vulkan:0", "twice"},
      {"vulkan:no-such-gpu", "no Vulkan device named like 'no-such-gpu'"},
      {"vulkan:", "after 'vulkan:'"},
      {"auto,cpu", "'auto' stands alone"},
      {"all,vulkan", "'all' stands alone"},
      {"metal", "unknown device 'metal'"},
  };
  for (const auto& [list, what] : cases) {
    auto r = run_raio(kFrame + "--backend " + list + " -o " + out.string());
    EXPECT_NE(r.exit_code, 0) << list;
    EXPECT_LT(r.exit_code, 128) << "crashed: " << list;
    EXPECT_EQ(line_count(r.out), 1) << list << "\n" << r.out;
    EXPECT_EQ(r.out.rfind("raio: error: --backend: ", 0), 0u) << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << list << "\n" << r.out;
    EXPECT_FALSE(fs::exists(out)) << list;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(CliDevices, HybridFrameIsTheSingleDeviceFrame) {
  const fs::path dir = raio::test::temp_dir("cli-devices-hybrid");
  const fs::path one = dir / "cpu.exr", both = dir / "both.exr", all = dir / "all.exr", stats = dir / "s.json";
  auto a = run_raio(kFrame + "--aov depth,normal,albedo,primid --backend cpu -q -o " + one.string());
  ASSERT_EQ(a.exit_code, 0) << a.out;
  auto b = run_raio(kFrame + "--aov depth,normal,albedo,primid --backend cpu,vulkan --validation -o " + both.string() +
                    " --stats " + stats.string());
  ASSERT_EQ(b.exit_code, 0) << b.out;
  EXPECT_EQ(pixels_of(one), pixels_of(both));
  auto c = run_raio(kFrame + "--aov depth,normal,albedo,primid --backend all -q -o " + all.string());
  ASSERT_EQ(c.exit_code, 0) << c.out;
  EXPECT_EQ(pixels_of(one), pixels_of(all));
  // The summary names each device and its share.
  EXPECT_NE(b.out.find("raio: cpu "), std::string::npos) << b.out;
  EXPECT_NE(b.out.find(", vulkan:0 "), std::string::npos) << b.out;
  std::ifstream f(stats);
  const nlohmann::json j = nlohmann::json::parse(f);
  ASSERT_EQ(j["devices"].size(), 2u);
  double share = 0.0;
  std::uint64_t pixels = 0;
  for (const auto& d : j["devices"]) {
    for (const char* k : {"name", "backend", "device", "tiles", "pixels", "busy_ms", "idle_ms", "bytes_host_device", "stages"})
      EXPECT_TRUE(d.contains(k)) << k;
    share += d["share"].get<double>();
    pixels += d["pixels"].get<std::uint64_t>();
  }
  EXPECT_DOUBLE_EQ(share, 1.0);
  EXPECT_EQ(pixels, 96u * 64u);  // each pixel rendered once
  EXPECT_EQ(j["devices"][0]["bytes_host_device"], 0);  // the CPU's film is the host's
  // The Vulkan device's film crossed once: its pixels' sums and AOVs, plus per-submit readbacks.
  const std::uint64_t vk_pixels = j["devices"][1]["pixels"];
  const std::uint64_t vk_bytes = j["devices"][1]["bytes_to_host"];
  EXPECT_GE(vk_bytes, vk_pixels * (16 + 32));
  EXPECT_LT(vk_bytes, vk_pixels * (16 + 32) + 64 * 1024);
  EXPECT_EQ(j["bytes_host_device"].get<std::uint64_t>(),
            j["devices"][0]["bytes_host_device"].get<std::uint64_t>() + j["devices"][1]["bytes_host_device"].get<std::uint64_t>());
}

TEST(CliDevices, AFailingDeviceIsOneWarningAndTheSameImage) {
  // With RAIO_INJECT_FAULT the deal waits for every device's kernels (otherwise a Vulkan
  // device still compiling sits out a frame the CPU finishes first), so the device asked to
  // fail is in the frame; big enough that it takes tiles before the other has finished.
  const std::string kFrame = "render paper:f9 --width 768 --height 576 --spp 2 --threads 1 ";
  const fs::path dir = raio::test::temp_dir("cli-devices-fault");
  const fs::path one = dir / "cpu.png", out = dir / "fault.png";
  ASSERT_EQ(run_raio(kFrame + "--backend vulkan -q -o " + out.string()).exit_code, 0);
  ASSERT_EQ(run_raio(kFrame + "--backend cpu -q -o " + one.string()).exit_code, 0);
  for (const char* fault : {"vulkan:0@0", "vulkan:0@resolve", "cpu@0"}) {
    fs::remove(out);
    auto r = run_command(std::string("RAIO_INJECT_FAULT=") + fault + " " + RAIO_EXE + " " + kFrame +
                         "--backend cpu,vulkan -q -o " + out.string());
    EXPECT_EQ(r.exit_code, 0) << fault << "\n" << r.out;
    EXPECT_EQ(line_count(r.out), 1) << fault << "\n" << r.out;
    const std::string device = std::string(fault).substr(0, std::string(fault).find('@'));
    EXPECT_EQ(r.out.rfind("raio: warning: device " + device + " failed during the frame", 0), 0u) << r.out;
    EXPECT_EQ(pixels_of(one), pixels_of(out)) << fault;
  }
  fs::remove(out);
  auto r = run_command(std::string("RAIO_INJECT_FAULT=cpu@0,vulkan:0@0 ") + RAIO_EXE + " " + kFrame +
                       "--backend cpu,vulkan -q -o " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(line_count(r.out), 1) << r.out;
  EXPECT_EQ(r.out.rfind("raio: error: render: every device failed", 0), 0u) << r.out;
  EXPECT_FALSE(fs::exists(out));
  auto bad = run_command(std::string("RAIO_INJECT_FAULT=nonsense ") + RAIO_EXE + " " + kFrame + "--backend cpu -o " +
                         out.string());
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_EQ(line_count(bad.out), 1) << bad.out;
  EXPECT_FALSE(fs::exists(out));
}
