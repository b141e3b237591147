// --threads of a render or the preview: 0 means all hardware threads; a count above them is
// clamped to them with a note (a compute-bound renderer only loses to oversubscription);
// outside 0..4096 (kMaxThreads) it is refused.
#pragma once

namespace raio::app {

inline constexpr const char* kThreadsHelp =
    "CPU threads (0: all hardware threads; more than those is clamped to them, with a note; at most 4096)";

// The thread count to run with; throws raio::UsageError(where = flag) out of range.
int thread_count(long requested, const char* flag = "--threads");

}  // namespace raio::app
