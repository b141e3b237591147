// Progress with elapsed time and ETA on stderr, shown only for work that runs over a second.
#pragma once
#include <chrono>
#include <string>

namespace raio::app {

class Progress {
 public:
  Progress(std::string label, bool enabled);
  void update(double fraction);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool tty_;
  bool shown_ = false;
  double last_shown_ = -1.0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace raio::app
