// Backend-neutral statistics for the profiler: summaries of repeated timings, image error
// against a reference, and the Pareto front of (time, error) points. Pure functions, no I/O.
#pragma once
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace raio {

struct Summary {
  double mean = 0.0;
  double median = 0.0;
  double stddev = 0.0;  // sample standard deviation (n - 1); 0 for a single value
  double min = 0.0;
  double max = 0.0;
  std::size_t n = 0;
};

// Throws raio::Error when values is empty.
Summary summarize(const std::vector<double>& values);

struct ImageError {
  double rmse = 0.0;            // over all pixels and the three channels, linear radiance
  double share_over = 0.0;      // fraction of pixels with any sRGB 8-bit channel off by more than the threshold
  std::size_t pixels_over = 0;
};

// threshold_levels: in sRGB 8-bit levels (2 = barely visible on a calibrated screen).
// Throws raio::Error when the images differ in size or are empty.
ImageError image_error(const std::vector<glm::vec3>& image, const std::vector<glm::vec3>& reference,
                       double threshold_levels);

// Indices of the points no other point beats in both coordinates (smaller is better in
// both); ties are kept. Returned in increasing x.
std::vector<std::size_t> pareto_front(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace raio
