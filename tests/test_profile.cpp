// raio profile as a user runs it: the JSON of every mode checked against independent
// expectations (pixel counts x spp for ray counts, the other backend for shadow-ray counts,
// closed forms for the statistics), and bad input giving one error line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "engine/error.h"
#include "profile_stats.h"
#include "support/render_helpers.h"

namespace fs = std::filesystem;
using nlohmann::json;
using raio::test::line_count;
using raio::test::run_raio;

namespace {

json read_json(const fs::path& p) {
  std::ifstream f(p);
  return json::parse(f);
}

// Vulkan is required where the build has it: lavapipe is installed on every machine we test on.
// Two configurations, each device on its own ("cpu,vulkan" would be one, both at once).
const char* kBackends = "cpu vulkan";

std::vector<std::string> stage_names(const json& config) {
  std::vector<std::string> out;
  for (const auto& s : config["stages"]) out.push_back(s["name"]);
  return out;
}

}  // namespace

TEST(ProfileStats, SummaryMatchesClosedForm) {
  // {1, 2, 3, 4}: mean 2.5, median 2.5, sample variance 5/3.
  const raio::Summary s = raio::summarize({4.0, 1.0, 3.0, 2.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_NEAR(s.stddev, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_EQ(s.min, 1.0);
  EXPECT_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(raio::summarize({3.0, 1.0, 2.0}).median, 2.0);
  EXPECT_THROW(raio::summarize({}), raio::Error);
}

TEST(ProfileStats, ImageErrorAndParetoByHand) {
  std::vector<glm::vec3> ref(4, glm::vec3(0.5f)), img = ref;
  EXPECT_EQ(raio::image_error(ref, ref, 2.0).rmse, 0.0);
  img[1] = glm::vec3(0.5f, 0.5f, 0.9f);  // one channel of one pixel off by 0.4: rmse = 0.4 / sqrt(12)
  const raio::ImageError e = raio::image_error(img, ref, 2.0);
  EXPECT_NEAR(e.rmse, 0.4 / std::sqrt(12.0), 1e-6);
  EXPECT_EQ(e.pixels_over, 1u);
  EXPECT_DOUBLE_EQ(e.share_over, 0.25);
  EXPECT_THROW(raio::image_error(img, std::vector<glm::vec3>(3), 2.0), raio::Error);
  // (time, error): (1,5) (2,3) (3,4) dominated by (2,3), (4,1).
  const auto front = raio::pareto_front({1, 2, 3, 4}, {5, 3, 4, 1});
  EXPECT_EQ(front, (std::vector<std::size_t>{0, 1, 3}));
}

TEST(Profile, EveryStageOfEveryBackend) {
  auto dir = raio::test::temp_dir("profile-stages");
  const fs::path j = dir / "p.json", c = dir / "p.csv", t = dir / "p.trace.json";
  auto r = run_raio(std::string("profile paper:f9 --backend ") + kBackends +
                    " --threads 1,2 --runs 3 --warmup 1 --width 48 --height 32 --spp 2 --json " + j.string() +
                    " --csv " + c.string() + " --trace " + t.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("FRAME"), std::string::npos) << r.out;
  const json p = read_json(j);
  ASSERT_EQ(p["configs"].size(), 3u);
  std::map<std::string, json> by;
  for (const auto& cfg : p["configs"]) by[cfg["label"]] = cfg;
  ASSERT_TRUE(by.count("cpu-1t") && by.count("cpu-2t") && by.count("vulkan")) << p.dump(1);
  const std::uint64_t primary = 48 * 32 * 2;  // pixels x spp
  for (const auto& [label, cfg] : by) {
    EXPECT_EQ(stage_names(cfg), (std::vector<std::string>{"raygen", "intersect", "shade", "occlude"})) << label;
    const json& f = cfg["frame"];
    EXPECT_EQ(cfg["runs"], 3);
    for (const auto& s : cfg["stages"]) {
      for (const char* k : {"mean_ms", "median_ms", "min_ms", "max_ms"}) EXPECT_GT(s[k].get<double>(), 0.0) << label << k;
      EXPECT_LE(s["min_ms"].get<double>(), s["median_ms"].get<double>());
      EXPECT_LE(s["median_ms"].get<double>(), s["max_ms"].get<double>());
      EXPECT_GE(s["stddev_ms"].get<double>(), 0.0);
      EXPECT_GT(s["bytes"].get<std::uint64_t>(), 0u);
      EXPECT_GT(s["mrays_per_s"].get<double>(), 0.0);
    }
    // Items are the rays each stage traced: F9 has no mirrors, so intersect sees only camera rays.
    EXPECT_EQ(cfg["stages"][0]["items"], primary) << label;
    EXPECT_EQ(cfg["stages"][1]["items"], primary) << label;
    EXPECT_EQ(cfg["stages"][3]["items"], f["rays"]["shadow"]) << label;
    EXPECT_EQ(f["rays"]["primary"], primary);
    EXPECT_EQ(f["rays"]["total"].get<std::uint64_t>(),
              primary + f["rays"]["shadow"].get<std::uint64_t>() + f["rays"]["reflection"].get<std::uint64_t>());
    // The frame is the stages plus what lies between them (submission, readback).
    const double sum = f["stage_sum_mean_ms"], frame = f["mean_ms"];
    EXPECT_LE(sum, frame * 1.02) << label;
    // What lies between stages is mostly fixed cost (a submit, a fence, a copy out): allow it
    // 10 ms on top of the share, so a loaded machine's scheduling does not fail the test.
    EXPECT_GE(sum, frame * (cfg["backend"] == "cpu" ? 0.8 : 0.4) - 10.0) << label;
  }
  // The other backend is the oracle for the shadow-ray count: the same scene, the same rays.
  EXPECT_EQ(by["vulkan"]["frame"]["rays"]["shadow"], by["cpu-1t"]["frame"]["rays"]["shadow"]);
  EXPECT_GT(by["cpu-1t"]["frame"]["rays"]["shadow"].get<std::uint64_t>(), 0u);

  // CSV: header, then 3 configs x (4 stages + frame).
  std::ifstream cf(c);
  std::string all((std::istreambuf_iterator<char>(cf)), {});
  EXPECT_EQ(line_count(all), 1 + 3 * 5);
  // Trace: per configuration a track of frames and one per device; per run one frame slice; per
  // tile a tile slice on its device's track with one slice per pass of the graph inside it.
  const json tr = read_json(t);
  int names = 0;
  std::map<std::string, int> by_cat;
  for (const auto& e : tr["traceEvents"]) {
    if (e["ph"] == "M" && e["name"] == "thread_name") ++names;
    if (e["ph"] == "X") {
      by_cat[e["cat"]]++;
      EXPECT_GE(e["dur"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(names, 3 + 3);
  EXPECT_EQ(by_cat["frame"], 3 * 3);
  int tiles = 0;
  for (const auto& [label, cfg] : by) {
    ASSERT_EQ(cfg["devices"].size(), 1u) << label;
    EXPECT_DOUBLE_EQ(cfg["devices"][0]["share_median"].get<double>(), 1.0) << label;
    tiles += 3 * cfg["devices"][0]["tiles"].get<int>();
  }
  EXPECT_EQ(by_cat["tile"], tiles);
  // F9's graph: raygen, the bookkeeping pass, intersect, shade, occlude.
  EXPECT_EQ(by_cat["raygen"] + by_cat[""] + by_cat["intersect"] + by_cat["shade"] + by_cat["occlude"], 5 * tiles);
}

// `--backend cpu,vulkan` is one configuration: each frame over both devices at once, with the
// same rays as either device alone, every pixel once (the shares add up to the frame).
TEST(Profile, DeviceListIsOneConfiguration) {
  auto dir = raio::test::temp_dir("profile-hybrid");
  const fs::path j = dir / "h.json", t = dir / "h.trace.json";
  auto r = run_raio("profile paper:f9 --backend cpu cpu,vulkan --threads 1 --runs 3 --warmup 1 --width 64 --height 48 "
                    "--json " + j.string() + " --trace " + t.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json p = read_json(j);
  ASSERT_EQ(p["configs"].size(), 2u);
  const json& single = p["configs"][0];
  const json& both = p["configs"][1];
  EXPECT_EQ(both["label"], "cpu-1t+vulkan");
  EXPECT_EQ(both["backend"], "cpu+vulkan");
  EXPECT_EQ(both["frame"]["rays"], single["frame"]["rays"]);
  ASSERT_EQ(both["devices"].size(), 2u);
  EXPECT_EQ(both["devices"][0]["name"], "cpu");
  EXPECT_EQ(both["devices"][1]["name"].get<std::string>().rfind("vulkan:", 0), 0u);
  double shares = 0.0;
  for (const auto& d : both["devices"]) shares += d["share_median"].get<double>();
  EXPECT_NEAR(shares, 1.0, 0.05);  // medians of each share, so near rather than exact
  // A track per device of the hybrid configuration.
  const json tr = read_json(t);
  std::set<std::string> tracks;
  for (const auto& e : tr["traceEvents"])
    if (e["ph"] == "M" && e["name"] == "thread_name") tracks.insert(e["args"]["name"]);
  EXPECT_TRUE(tracks.count("cpu-1t+vulkan: cpu")) << tr.dump();
  EXPECT_TRUE(tracks.count("cpu-1t+vulkan: " + both["devices"][1]["name"].get<std::string>()));
  // On each device's track a slice per tile, and the passes that rendered it inside it; over
  // the device tracks the tiles of each measured frame cover its pixels once.
  std::map<int, std::string> track_name;
  for (const auto& e : tr["traceEvents"])
    if (e["ph"] == "M" && e["name"] == "thread_name") track_name[e["tid"].get<int>()] = e["args"]["name"];
  std::map<int, std::vector<std::pair<double, double>>> tiles_on, passes_on;
  std::map<int, std::uint64_t> frame_pixels;
  for (const auto& e : tr["traceEvents"]) {
    if (e["ph"] != "X" || track_name[e["tid"].get<int>()].rfind("cpu-1t+vulkan: ", 0) != 0) continue;
    const double t0 = e["ts"].get<double>(), t1 = t0 + e["dur"].get<double>();
    if (e["cat"] == "tile") {
      tiles_on[e["tid"].get<int>()].push_back({t0, t1});
      frame_pixels[e["args"]["frame"].get<int>()] += e["args"]["pixels"].get<std::uint64_t>();
    } else {
      passes_on[e["tid"].get<int>()].push_back({t0, t1});
    }
  }
  ASSERT_EQ(frame_pixels.size(), 3u);  // --runs 3
  for (const auto& [frame, px] : frame_pixels) EXPECT_EQ(px, 64u * 48u) << "frame " << frame;
  for (const auto& [tid, tiles] : tiles_on) {
    // Whether slice `in` lies inside slice `out` (1 us of rounding either side). Pairs, not
    // structured bindings: clang 14 (the sanitizer job) cannot capture those in a lambda.
    auto inside = [](const std::pair<double, double>& in, const std::pair<double, double>& out) {
      return in.first >= out.first - 1.0 && in.second <= out.second + 1.0;
    };
    for (const auto& t : tiles)
      EXPECT_TRUE(std::any_of(passes_on[tid].begin(), passes_on[tid].end(), [&](const auto& q) { return inside(q, t); }))
          << track_name[tid] << " tile at " << t.first << " us holds no pass";
    for (const auto& p : passes_on[tid])
      EXPECT_TRUE(std::any_of(tiles.begin(), tiles.end(), [&](const auto& q) { return inside(p, q); }))
          << track_name[tid] << " pass at " << p.first << " us lies in no tile";
  }
}

TEST(Profile, PaperSuiteCoversF5ToF9OnBothBackends) {
  auto dir = raio::test::temp_dir("profile-suite");
  const fs::path j = dir / "s.json";
  auto r = run_raio(std::string("profile --suite paper --backend ") + kBackends +
                    " --threads 1 --runs 2 --warmup 1 --width 32 --height 32 --baseline cpu-1t --json " + j.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json s = read_json(j);
  std::vector<std::string> tests;
  for (const auto& t : s["tests"]) tests.push_back(t["test"]);
  EXPECT_EQ(tests, (std::vector<std::string>{"F5", "F6", "F7", "F8", "F9"}));
  const std::map<std::string, std::vector<std::string>> stages = {
      {"F5", {"fill"}}, {"F6", {"fill"}}, {"F7", {"raygen", "shade"}},
      {"F8", {"raygen", "intersect", "shade", "occlude"}}, {"F9", {"raygen", "intersect", "shade", "occlude"}}};
  for (const auto& t : s["tests"]) {
    ASSERT_EQ(t["configs"].size(), 2u);
    EXPECT_EQ(t["configs"][0]["label"], "cpu-1t");
    EXPECT_EQ(t["configs"][1]["label"], "vulkan");
    EXPECT_DOUBLE_EQ(t["configs"][0]["speedup"].get<double>(), 1.0);  // the baseline against itself
    for (const auto& c : t["configs"]) {
      EXPECT_EQ(stage_names(c), stages.at(t["test"])) << t["test"];
      EXPECT_GT(c["frame"]["median_ms"].get<double>(), 0.0);
      EXPECT_EQ(c["stages"][0]["items"], 32 * 32) << t["test"];  // one item per pixel
    }
  }
}

TEST(Profile, AccuracyErrorFallsWithSamples) {
  auto dir = raio::test::temp_dir("profile-accuracy");
  const fs::path j = dir / "a.json";
  auto r = run_raio("profile --accuracy paper:f9 --backend cpu --threads 2 --width 24 --height 24 --spp-list 1,4,16,64 "
                    "--reference-spp 64 --runs 1 --json " + j.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json a = read_json(j);
  EXPECT_EQ(a["reference"]["rmse_self"].get<double>(), 0.0);
  EXPECT_GT(a["reference"]["rmse_between_seeds"].get<double>(), 0.0);  // independent seeds really differ
  std::map<std::string, std::vector<double>> rmse;  // by accel/method, in spp order
  bool any_pareto = false;
  for (const auto& p : a["points"]) {
    rmse[p["accel"].get<std::string>() + " " + p["method"].get<std::string>()].push_back(p["rmse"]);
    any_pareto |= p["pareto"].get<bool>();
    EXPECT_GT(p["median_ms"].get<double>(), 0.0);
  }
  EXPECT_TRUE(any_pareto);
  ASSERT_EQ(rmse["bvh watertight"].size(), 4u);
  for (std::size_t i = 1; i < 4; ++i) EXPECT_LT(rmse["bvh watertight"][i], rmse["bvh watertight"][i - 1]) << i;
  // The list finds the same closest hits as the BVH: the same error at every spp.
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(rmse["list watertight"][i], rmse["bvh watertight"][i], 1e-6);
}

TEST(Profile, StabilityWatertightHasNoHolesOnSharedEdges) {
  auto dir = raio::test::temp_dir("profile-stability");
  const fs::path j = dir / "st.json";
  auto r = run_raio(std::string("profile --stability --backend ") + kBackends +
                    " --threads 1 --width 16 --accumulation-spp 64 --json " + j.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json s = read_json(j);
  int checked = 0;
  for (const auto& c : s["cases"]) {
    for (const auto& res : c["results"]) {
      EXPECT_EQ(res["pixels"], c["case"] == "float_accumulation" ? 64 : 256);
      if (c["case"] == "shared_edges" && res["method"] == "watertight") {
        EXPECT_EQ(res["holes"], 0) << res["config"];
        ++checked;
      }
      // Triangles of 2 x area < 1e-3 fail the paper's absolute determinant test (1.6e-7 here).
      if (c["case"] == "tiny_scale" && res["method"] == "mt-epsilon") {
        EXPECT_EQ(res["holes"], 256) << res["config"];
      }
    }
  }
  EXPECT_EQ(checked, 2);  // cpu and vulkan
}

TEST(Profile, ChartIsDrawn) {
  auto dir = raio::test::temp_dir("profile-chart");
  const fs::path svg = dir / "c.svg";
  auto r = run_raio("profile paper:f8 --backend cpu --threads 1 --runs 2 --warmup 0 --width 16 --height 16 -q --chart " +
                    svg.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  std::ifstream f(svg);
  std::string text((std::istreambuf_iterator<char>(f)), {});
  EXPECT_NE(text.find("<svg"), std::string::npos);
}

TEST(Profile, BadInputIsOneLineAndNonZero) {
  auto dir = raio::test::temp_dir("profile-bad");
  const std::string ok = " --width 8 --height 8 --runs 1 ";
  const std::pair<std::string, std::string> cases[] = {
      {"profile --backend metal" + ok, "--backend"},
      {"profile --backend cpu --runs 0", "--runs"},
      {"profile --backend cpu --threads 0" + ok, "--threads"},
      {"profile --backend cpu" + ok + "--json /nonexistent-folder/x.json", "--json"},
      {"profile --backend cpu" + ok + "--suite spec2000", "--suite"},
      {"profile --backend cpu --suite paper" + ok + "--baseline vulkan", "--baseline"},
      {"profile --backend cpu" + ok + "--chart " + (dir / "x.jpg").string(), "--chart"},
      {"profile --backend cpu --accuracy --stability" + ok, "choose one"},
      {"profile no-such-file.gltf --backend cpu" + ok, "no-such-file.gltf"},
  };
  for (const auto& [args, what] : cases) {
    auto r = run_raio(args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_LT(r.exit_code, 128) << "crashed: " << args;
    EXPECT_EQ(line_count(r.out), 1) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(what), std::string::npos) << args << "\n" << r.out;
  }
  EXPECT_TRUE(fs::is_empty(dir));
}
