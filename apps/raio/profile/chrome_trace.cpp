#include "chrome_trace.h"

namespace raio {

nlohmann::json chrome_trace(const std::string& process_name, const std::vector<TraceTrack>& tracks) {
  nlohmann::json events = nlohmann::json::array();
  events.push_back({{"name", "process_name"}, {"ph", "M"}, {"pid", 1}, {"tid", 0}, {"args", {{"name", process_name}}}});
  for (std::size_t t = 0; t < tracks.size(); ++t) {
    const int tid = int(t) + 1;
    events.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", tid}, {"args", {{"name", tracks[t].name}}}});
    // Keeps the tracks in the order given rather than by name.
    events.push_back({{"name", "thread_sort_index"}, {"ph", "M"}, {"pid", 1}, {"tid", tid}, {"args", {{"sort_index", tid}}}});
    for (const auto& s : tracks[t].slices)
      events.push_back({{"name", s.name}, {"cat", s.category}, {"ph", "X"}, {"pid", 1}, {"tid", tid},
                        {"ts", s.start_us}, {"dur", s.dur_us}, {"args", s.args}});
  }
  return {{"traceEvents", events}, {"displayTimeUnit", "ms"}};
}

}  // namespace raio
