// The "did you mean" guesses (apps/common/suggest.h) against distances worked out by hand.
#include <gtest/gtest.h>

#include "suggest.h"

using raio::app::closest;
using raio::app::did_you_mean;
using raio::app::edit_distance;

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndTranspositions) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("spp", ""), 3u);
  EXPECT_EQ(edit_distance("render", "render"), 0u);
  EXPECT_EQ(edit_distance("rendr", "render"), 1u);    // one insertion
  EXPECT_EQ(edit_distance("renderr", "render"), 1u);  // one deletion
  EXPECT_EQ(edit_distance("rander", "render"), 1u);   // one substitution
  EXPECT_EQ(edit_distance("rednre", "render"), 2u);   // two transpositions
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // the textbook case
  // Optimal string alignment, not full Damerau: "ca" -> "abc" is 3, not 2.
  EXPECT_EQ(edit_distance("ca", "abc"), 3u);
}

TEST(Suggest, NearestNameOnlyWhenTheIntentIsPlain) {
  const std::vector<std::string> opts = {"--spp", "--width", "--height", "--threads", "--depth", "--output", "--seed"};
  EXPECT_EQ(closest("--spq", opts), "--spp");
  EXPECT_EQ(closest("--widht", opts), "--width");
  EXPECT_EQ(closest("--WIDTH", opts), "--width");  // case does not count
  EXPECT_EQ(closest("--thread", opts), "--threads");
  EXPECT_EQ(closest("--xyz", opts), "");           // 3 edits from everything
  EXPECT_EQ(closest("--", opts), "");
  // Names other renderers use.
  EXPECT_EQ(closest("--samples", opts), "--spp");
  EXPECT_EQ(closest("--nthreads", opts), "--threads");
  EXPECT_EQ(closest("--outfile", opts), "--output");
  EXPECT_EQ(closest("--maxdepth", opts), "--depth");
  // A synonym whose target is not among the candidates suggests nothing from it.
  EXPECT_EQ(closest("--samples", {"--width"}), "");
  // A unique prefix wins; an ambiguous one falls back to distance.
  EXPECT_EQ(closest("--environ", {"--environment", "--environment-scale", "--exposure"}), "");
  EXPECT_EQ(closest("--expo", {"--environment", "--exposure"}), "--exposure");
  // Equally near candidates: no guess.
  EXPECT_EQ(closest("bat", {"cat", "hat"}), "");
  EXPECT_EQ(did_you_mean("rendr", {"render", "info", "profile"}), " (did you mean render?)");
  EXPECT_EQ(did_you_mean("zzz", {"render", "info", "profile"}), "");
}
