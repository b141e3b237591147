// The profiler's options and its four modes; each mode returns what the command writes.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chrome_trace.h"
#include "engine/render_settings.h"
#include "profile_runner.h"

namespace raio::app {

struct ProfileOptions {
  bool no_textures = false;  // load glTF materials with their factors only (texture cost figures)
  std::string scene = "paper:f9";
  RenderSettings settings;  // width, height, spp, depth, seed, method, accel
  std::vector<std::string> backends;  // device lists, one per configuration; empty: cpu, plus vulkan when a device exists
  std::string balance = "guided";
  std::vector<int> threads;           // empty: 1 and all hardware threads
  std::string device;
  bool validation = false;
  std::uint32_t runs = 20;
  std::uint32_t warmup = 2;
  std::string json, csv, trace, chart;
  std::string suite;  // "" or "paper"
  std::string baseline;
  bool accuracy = false;
  bool stability = false;
  std::vector<std::uint32_t> spp_list{1, 4, 16, 64, 256};
  std::uint32_t reference_spp = 256;
  double threshold = 2.0;  // sRGB 8-bit levels
  std::uint32_t list_max = 5000;  // --accuracy: the list method only up to this many triangles
  std::uint32_t accumulation_spp = 16384;
  bool width_set = false, height_set = false, runs_set = false;
  bool quiet = false;
};

struct ProfileOutput {
  nlohmann::json json;
  std::string csv;
  std::vector<TraceTrack> tracks;
};

ProfileOutput run_stage_profile(const ProfileOptions& o);
ProfileOutput run_paper_suite(const ProfileOptions& o);
ProfileOutput run_accuracy(const ProfileOptions& o);
ProfileOutput run_stability(const ProfileOptions& o);

// Shared by the modes.
std::vector<Engine> engines_for(const ProfileOptions& o);
nlohmann::json header_json(const std::string& mode, const ProfileOptions& o);
void add_tracks(std::vector<TraceTrack>& tracks, const std::vector<ConfigTimings>& timings);

}  // namespace raio::app
