#include "progress.h"

#include <unistd.h>

#include <cstdio>

namespace raio::app {

Progress::Progress(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), tty_(::isatty(2) != 0), start_(std::chrono::steady_clock::now()) {}

void Progress::update(double f) {
  if (!enabled_) return;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (el < 1.0 || f >= 1.0) return;
  // A terminal gets a live line; a log gets a line per tenth.
  if (!tty_ && f - last_shown_ < 0.1) return;
  last_shown_ = f;
  const double eta = f > 0.0 ? el * (1.0 - f) / f : 0.0;
  const int width = 30;
  const int fill = int(f * width);
  std::string bar(std::size_t(fill), '#');
  bar.append(std::size_t(width - fill), '.');
  std::fprintf(stderr, "%s%s [%s] %3.0f%%  %.1f s elapsed, ETA %.1f s%s", tty_ ? "\r" : "", label_.c_str(),
               bar.c_str(), f * 100.0, el, eta, tty_ ? "" : "\n");
  std::fflush(stderr);
  shown_ = true;
}

void Progress::finish() {
  if (shown_ && tty_) std::fprintf(stderr, "\n");
  shown_ = false;
}

}  // namespace raio::app
