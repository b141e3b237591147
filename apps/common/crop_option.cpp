#include "crop_option.h"

#include <charconv>
#include <cmath>
#include <vector>

#include "engine/error.h"

namespace raio::app {
namespace {

std::vector<std::string> fields_of(const std::string& flag, const std::string& text, const char* form) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out.size() != 4)
    throw Error(flag, "expected " + std::string(form) + " (four comma-separated numbers), got '" + text + "'");
  return out;
}

template <typename T>
T number(const std::string& flag, const std::string& field, const char* kind) {
  T v{};
  const char* end = field.data() + field.size();
  auto [ptr, ec] = std::from_chars(field.data(), end, v);
  if (field.empty() || ec != std::errc() || ptr != end)
    throw Error(flag, "'" + field + "' is not " + kind);
  return v;
}

std::string size_text(std::uint32_t w, std::uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

PixelRect parse_crop(const std::string& text, std::uint32_t width, std::uint32_t height) {
  const char* flag = "--crop";
  const auto f = fields_of(flag, text, "X0,Y0,X1,Y1");
  std::uint64_t v[4];
  for (int i = 0; i < 4; ++i) v[i] = number<std::uint64_t>(flag, f[std::size_t(i)], "a non-negative integer");
  if (v[0] >= v[2] || v[1] >= v[3])
    throw Error(flag, text + " is empty or reversed (X0 < X1 and Y0 < Y1 are needed; the bounds are half-open)");
  if (v[2] > width || v[3] > height)
    throw Error(flag, text + " lies outside the " + size_text(width, height) + " image");
  return {std::uint32_t(v[0]), std::uint32_t(v[1]), std::uint32_t(v[2] - v[0]), std::uint32_t(v[3] - v[1])};
}

PixelRect parse_crop_window(const std::string& text, std::uint32_t width, std::uint32_t height) {
  const char* flag = "--crop-window";
  const auto f = fields_of(flag, text, "FX0,FX1,FY0,FY1");
  float v[4];
  for (int i = 0; i < 4; ++i) {
    v[i] = number<float>(flag, f[std::size_t(i)], "a number");
    if (!(v[i] >= 0.0f && v[i] <= 1.0f)) throw Error(flag, "'" + f[std::size_t(i)] + "' is outside [0, 1]");
  }
  if (v[0] >= v[1] || v[2] >= v[3])
    throw Error(flag, text + " is empty or reversed (FX0 < FX1 and FY0 < FY1 are needed)");
  auto px = [](std::uint32_t side, float t) { return std::uint32_t(std::ceil(float(side) * t)); };
  const std::uint32_t x0 = px(width, v[0]), x1 = px(width, v[1]), y0 = px(height, v[2]), y1 = px(height, v[3]);
  if (x0 >= x1 || y0 >= y1)
    throw Error(flag, text + " holds no pixel of the " + size_text(width, height) + " image");
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace raio::app
