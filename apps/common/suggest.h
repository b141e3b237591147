// "Did you mean ...?" for mistyped commands, options and choices: the closest candidate by
// edit distance (a transposition counts as one edit), a unique prefix, or the name another
// renderer's command line uses for the same thing (pbrt's --nthreads, Blender's --samples).
#pragma once
#include <string>
#include <vector>

#include "engine/error.h"

namespace raio::app {

// The best candidate for `word`, or "" when none is close. Candidates and word are compared
// without leading dashes; the candidate is returned as given.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean X?)" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

// Optimal-string-alignment distance (Damerau-Levenshtein without repeated edits of a substring).
std::size_t edit_distance(const std::string& a, const std::string& b);

// parse(text) (an engine parser that throws UsageError for an unknown name), rethrown with
// the suggestion: "--accel: unknown value 'bhv' (did you mean bvh?); one of auto, bvh, list".
template <class Parse>
auto parse_choice(const std::string& text, const char* flag, const std::vector<std::string>& names, Parse parse) {
  try {
    return parse(text);
  } catch (const UsageError&) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw UsageError(flag, "unknown value '" + text + "'" + did_you_mean(text, names) + "; one of " + list);
  }
}

}  // namespace raio::app
