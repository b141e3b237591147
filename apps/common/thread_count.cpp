#include "thread_count.h"

#include <string>
#include <thread>

#include "engine/render_settings.h"
#include "log.h"

namespace raio::app {

int thread_count(long requested, const char* flag) {
  validate_threads(requested, flag);
  const long hw = long(std::max(1u, std::thread::hardware_concurrency()));
  if (requested > hw) {
    log_note(std::string(flag) + " " + std::to_string(requested) + ": clamped to " + std::to_string(hw) +
             ", the hardware threads");
    return int(hw);
  }
  return int(requested);
}

}  // namespace raio::app
