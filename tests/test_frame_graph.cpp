// The frame graph's ordering, culling, lifetimes and barriers, checked against hazards worked
// out by hand for small graphs, and the standard render graph's shape.
#include <gtest/gtest.h>

#include "engine/error.h"
#include "engine/frame_graph.h"
#include "engine/frame_plan.h"

using namespace raio;

namespace {
bool has_barrier(const FrameGraph& g, PassId p, BufferId b, PassId producer, Barrier::Hazard h) {
  for (const auto& br : g.barriers_before(p))
    if (br.buffer == b && br.producer == producer && br.hazard == h) return true;
  return false;
}
}  // namespace

TEST(FrameGraph, DerivesReadAfterWriteAndWriteAfterRead) {
  FrameGraph g;
  BufferId a = g.add_buffer({"a", 4, 8, Lifetime::transient, false});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent, false});
  PassId p0 = g.add_pass({"produce", "x", Kernel::raygen, {}, {a}});
  PassId p1 = g.add_pass({"consume", "x", Kernel::shade, {a}, {out}});
  PassId p2 = g.add_pass({"overwrite", "x", Kernel::raygen, {}, {a}});
  PassId p3 = g.add_pass({"consume2", "x", Kernel::shade, {a, out}, {out}});
  g.compile();
  ASSERT_EQ(g.order().size(), 4u);
  EXPECT_TRUE(has_barrier(g, p1, a, p0, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(has_barrier(g, p2, a, p1, Barrier::Hazard::write_after_read));
  EXPECT_TRUE(has_barrier(g, p3, a, p2, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(has_barrier(g, p3, out, p1, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(g.barriers_before(p0).empty());
  EXPECT_EQ(g.lifetime(a).first, 0u);
  EXPECT_EQ(g.lifetime(a).second, 3u);
}

TEST(FrameGraph, CullsPassesNobodyReads) {
  FrameGraph g;
  BufferId a = g.add_buffer({"a", 4, 8, Lifetime::transient, false});
  BufferId unused = g.add_buffer({"unused", 4, 8, Lifetime::transient, false});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent, false});
  g.add_pass({"produce", "x", Kernel::raygen, {}, {a}});
  PassId dead = g.add_pass({"dead", "x", Kernel::raygen, {}, {unused}});
  g.add_pass({"consume", "x", Kernel::shade, {a}, {out}});
  g.compile();
  EXPECT_EQ(g.order().size(), 2u);
  EXPECT_TRUE(g.culled(dead));
}

TEST(FrameGraph, RejectsReadBeforeWriteAndDuplicateNames) {
  FrameGraph g;
  BufferId a = g.add_buffer({"a", 4, 8, Lifetime::transient, false});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent, false});
  g.add_pass({"consume", "x", Kernel::shade, {a}, {out}});
  EXPECT_THROW(g.compile(), Error);
  EXPECT_THROW(g.add_buffer({"a", 4, 8}), Error);
  EXPECT_THROW(g.add_pass({"consume", "x", Kernel::shade, {a}, {out}}), Error);
  EXPECT_THROW(g.add_pass({"bad", "x", Kernel::shade, {BufferId(99)}, {out}}), Error);
}

TEST(FramePlan, RenderGraphHasOneChainPerBounce) {
  FramePlanOptions o;
  o.tile_pixels = 1024;
  o.light_count = 2;
  o.bounces = 2;
  o.triangles = 10;
  o.materials = 1;
  RenderGraph rg = build_frame_graph(o);
  std::vector<std::string> names;
  for (PassId p : rg.graph.order()) names.push_back(rg.graph.pass(p).name);
  const std::vector<std::string> expect = {"raygen",  "intersect.0", "shade.0",     "occlude.0", "intersect.1",
                                           "shade.1", "occlude.1",   "intersect.2", "shade.2",   "occlude.2"};
  EXPECT_EQ(names, expect);
  EXPECT_EQ(rg.graph.buffer(rg.shadows).capacity, 2048u);
  // Bounce 1 reads the queue bounce 0's shade wrote.
  const PassDecl& i1 = rg.graph.pass(rg.graph.order()[4]);
  EXPECT_EQ(i1.items_from, rg.rays[1]);
  EXPECT_NE(rg.graph.to_text().find("barrier RAW rays.b after shade.0"), std::string::npos);
  EXPECT_NE(rg.graph.to_graphviz().find("digraph"), std::string::npos);
}

TEST(FramePlan, PaperTestsAreReducedGraphs) {
  FramePlanOptions o;
  o.tile_pixels = 64;
  o.kind = FrameKind::fill_x;
  EXPECT_EQ(build_frame_graph(o).graph.order().size(), 1u);
  o.kind = FrameKind::ray_direction;
  RenderGraph f7 = build_frame_graph(o);
  ASSERT_EQ(f7.graph.order().size(), 2u);
  EXPECT_EQ(f7.graph.pass(f7.graph.order()[1]).kernel, Kernel::shade_direction);
}
