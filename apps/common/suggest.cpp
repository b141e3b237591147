#include "suggest.h"

#include <algorithm>
#include <cctype>
#include <map>

namespace raio::app {
namespace {

std::string bare(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size() && s[i] == '-') ++i;
  std::string out = s.substr(i);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

// Names other renderers and tools use for options raio has under another name.
const std::map<std::string, std::string>& synonyms() {
  static const std::map<std::string, std::string> m = {
      {"samples", "spp"},          {"nsamples", "spp"},         {"sample-count", "spp"},
      {"samples-per-pixel", "spp"}, {"nthreads", "threads"},     {"jobs", "threads"},
      {"outfile", "output"},       {"out", "output"},           {"output-file", "output"},
      {"resolution", "width"},     {"xresolution", "width"},    {"yresolution", "height"},
      {"res", "width"},            {"maxdepth", "depth"},       {"max-depth", "depth"},
      {"bounces", "depth"},        {"verbose", "log-level"},    {"silent", "quiet"},
      {"gpu", "backend"},          {"lookat", "look-at"},       {"timelimit", "time-limit"},
      {"time", "time-limit"},      {"cropwindow", "crop-window"}, {"pixelbounds", "crop"},
      {"fov-deg", "fov"},          {"exr", "exr-type"},         {"bits", "bit-depth"},
  };
  return m;
}

}  // namespace

std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string w = bare(word);
  if (w.empty()) return {};
  if (auto it = synonyms().find(w); it != synonyms().end())
    for (const auto& c : candidates)
      if (bare(c) == it->second) return c;
  // A unique prefix ("--environ" for --environment).
  const std::string* prefix = nullptr;
  int prefixes = 0;
  for (const auto& c : candidates)
    if (bare(c).rfind(w, 0) == 0) {
      prefix = &c;
      ++prefixes;
    }
  if (prefixes == 1 && w.size() >= 2) return *prefix;
  // The nearest by edits, if near enough that the intent is plain: about one edit per three
  // letters (git's threshold is similar), and never a tie.
  std::size_t best = std::string::npos;
  const std::string* found = nullptr;
  bool tie = false;
  for (const auto& c : candidates) {
    const std::string b = bare(c);
    const std::size_t d = edit_distance(w, b);
    if (d < best) {
      best = d;
      found = &c;
      tie = false;
    } else if (d == best) {
      tie = true;
    }
  }
  if (!found || tie) return {};
  const std::size_t limit = std::max<std::size_t>(1, std::min(w.size(), bare(*found).size()) / 3);
  return best <= limit ? *found : std::string();
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string c = closest(word, candidates);
  return c.empty() ? std::string() : " (did you mean " + c + "?)";
}

}  // namespace raio::app
