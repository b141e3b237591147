#include "stop_signal.h"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <mutex>

#include "engine/temp_file.h"
#include "log.h"

namespace raio::app {
namespace {

// What the handler may touch: atomics and fixed storage only.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
constexpr int kSignals[] = {SIGINT, SIGTERM};
struct sigaction g_previous[2];
char g_message[160];

void on_signal(int sig) {
  if (!g_stop.exchange(true)) {
    g_signal.store(sig);
    const ssize_t ignored = ::write(STDERR_FILENO, g_message, std::strlen(g_message));
    (void)ignored;
    return;
  }
  // The second one: the previous handler (removes the temporaries, then the default action).
  for (std::size_t i = 0; i < 2; ++i)
    if (kSignals[i] == sig) ::sigaction(sig, &g_previous[i], nullptr);
  ::raise(sig);
}

}  // namespace

const std::atomic<bool>& stop_on_signals() {
  static std::once_flag once;
  std::call_once(once, [] {
    std::snprintf(g_message, sizeof g_message,
                  "\n%s: interrupted: finishing the sample pass in flight (again to quit at once)\n",
                  log_program().c_str());
    install_temp_file_signal_handlers();
    for (std::size_t i = 0; i < 2; ++i) {
      struct sigaction now {};
      if (::sigaction(kSignals[i], nullptr, &now) != 0 || now.sa_handler == SIG_IGN) continue;
      struct sigaction mine {};
      mine.sa_handler = on_signal;
      sigemptyset(&mine.sa_mask);
      g_previous[i] = now;
      ::sigaction(kSignals[i], &mine, nullptr);
    }
  });
  return g_stop;
}

int stop_signal() { return g_signal.load(); }

}  // namespace raio::app
