#include "profile_stats.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/error.h"
#include "engine/image_io.h"

namespace raio {

Summary summarize(const std::vector<double>& values) {
  if (values.empty()) throw Error("profile", "no timings to summarize");
  Summary s;
  s.n = values.size();
  std::vector<double> v = values;
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  s.median = (s.n % 2) ? v[s.n / 2] : 0.5 * (v[s.n / 2 - 1] + v[s.n / 2]);
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(s.n);
  if (s.n > 1) {
    double ss = 0.0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.stddev = std::sqrt(ss / double(s.n - 1));
  }
  return s;
}

ImageError image_error(const std::vector<glm::vec3>& image, const std::vector<glm::vec3>& reference,
                       double threshold_levels) {
  if (image.empty() || image.size() != reference.size())
    throw Error("accuracy", "image and reference differ in size (" + std::to_string(image.size()) + " vs " +
                                std::to_string(reference.size()) + " pixels)");
  ImageError e;
  double sum = 0.0;
  for (std::size_t i = 0; i < image.size(); ++i) {
    bool over = false;
    for (int c = 0; c < 3; ++c) {
      const double d = double(image[i][c]) - double(reference[i][c]);
      sum += d * d;
      // What a viewer of the PNG sees: the difference after the same sRGB encoding.
      const int a = linear_to_srgb8(image[i][c]);
      const int b = linear_to_srgb8(reference[i][c]);
      if (std::abs(a - b) > threshold_levels) over = true;
    }
    e.pixels_over += over;
  }
  e.rmse = std::sqrt(sum / double(3 * image.size()));
  e.share_over = double(e.pixels_over) / double(image.size());
  return e;
}

std::vector<std::size_t> pareto_front(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<std::size_t> idx(x.size());
  std::iota(idx.begin(), idx.end(), std::size_t(0));
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return x[a] != x[b] ? x[a] < x[b] : y[a] < y[b]; });
  std::vector<std::size_t> front;
  double best = INFINITY;
  // Sweeping by increasing time, a point is on the front when it beats every faster point's error.
  for (std::size_t i : idx) {
    if (y[i] < best || (!front.empty() && x[i] == x[front.back()] && y[i] == y[front.back()])) {
      front.push_back(i);
      best = std::min(best, y[i]);
    }
  }
  return front;
}

}  // namespace raio
