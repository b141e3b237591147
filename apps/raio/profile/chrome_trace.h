// Chrome trace event JSON (the format chrome://tracing and Perfetto open): one track (thread)
// per backend configuration, complete ("X") events for frames and passes.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace raio {

struct TraceSlice {
  std::string name;      // e.g. "intersect.0" or "frame 3"
  std::string category;  // stage name, or "frame"
  double start_us = 0.0;
  double dur_us = 0.0;
  nlohmann::json args = nlohmann::json::object();
};

struct TraceTrack {
  std::string name;  // e.g. "cpu 2 threads"
  std::vector<TraceSlice> slices;
};

// {"traceEvents": [...], "displayTimeUnit": "ms"}: thread_name metadata names each track.
nlohmann::json chrome_trace(const std::string& process_name, const std::vector<TraceTrack>& tracks);

}  // namespace raio
