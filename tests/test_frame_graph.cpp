// The frame graph's ordering, culling, lifetimes and barriers, checked against hazards worked
// out by hand for small graphs, and the standard render graph's shape: every pass's buffers at
// their bindings, the bookkeeping pass and its counter and dispatch buffers declared like any
// other, the hazards on them derived by the graph.
#include <gtest/gtest.h>

#include "engine/error.h"
#include "engine/frame_graph.h"
#include "engine/frame_plan.h"
#include "shared/bindings.h"

using namespace raio;

namespace {
bool has_barrier(const FrameGraph& g, PassId p, BufferId b, PassId producer, Barrier::Hazard h) {
  for (const auto& br : g.barriers_before(p))
    if (br.buffer == b && br.producer == producer && br.hazard == h) return true;
  return false;
}
PassDecl pass(const char* name, Kernel k, std::vector<Use> uses) { return {name, "x", k, std::move(uses)}; }
Use r(BufferId b, std::uint32_t binding = 0) { return {b, Access::read, binding}; }
Use w(BufferId b, std::uint32_t binding = 1) { return {b, Access::write, binding}; }
PassId find_pass(const FrameGraph& g, const std::string& name) {
  for (PassId p : g.order())
    if (g.pass(p).name == name) return p;
  return PassId(-1);
}
}  // namespace

TEST(FrameGraph, DerivesReadAfterWriteAndWriteAfterRead) {
  FrameGraph g;
  BufferId a = g.add_buffer({"a", 4, 8, Lifetime::transient});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent});
  PassId p0 = g.add_pass(pass("produce", Kernel::raygen, {w(a)}));
  PassId p1 = g.add_pass(pass("consume", Kernel::shade, {r(a), w(out)}));
  PassId p2 = g.add_pass(pass("overwrite", Kernel::raygen, {w(a)}));
  PassId p3 = g.add_pass(pass("consume2", Kernel::shade, {r(a), {out, Access::read_write, 1}}));
  g.compile();
  ASSERT_EQ(g.order().size(), 4u);
  EXPECT_TRUE(has_barrier(g, p1, a, p0, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(has_barrier(g, p2, a, p1, Barrier::Hazard::write_after_read));
  EXPECT_TRUE(has_barrier(g, p3, a, p2, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(has_barrier(g, p3, out, p1, Barrier::Hazard::read_after_write));
  EXPECT_FALSE(has_barrier(g, p3, out, p1, Barrier::Hazard::write_after_write));  // it reads it too: RAW covers it
  EXPECT_TRUE(g.barriers_before(p0).empty());
  EXPECT_EQ(g.lifetime(a).first, 0u);
  EXPECT_EQ(g.lifetime(a).second, 3u);
}

TEST(FrameGraph, AppendsAndIndirectArgumentsAreHazardsToo) {
  FrameGraph g;
  BufferDecl cd{"counters", 4, 4};
  cd.zeroed = true;
  BufferId counters = g.add_buffer(cd);
  BufferId args = g.add_buffer({"args", 12, 2});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent});
  // A counter appended to before anyone writes it: allowed, it starts at zero.
  PassId p0 = g.add_pass(pass("append", Kernel::shade, {{counters, Access::append, 0}, w(out)}));
  PassDecl bk = pass("bookkeeping", Kernel::queue_args, {{counters, Access::read_write, 0}, w(args, 2)});
  bk.dispatch = Dispatch::single;
  PassId p1 = g.add_pass(bk);
  PassDecl ind = pass("indirect", Kernel::intersect, {{args, Access::indirect, 2}, {out, Access::read_write, 1}});
  ind.dispatch = Dispatch::indirect;
  PassId p2 = g.add_pass(ind);
  PassDecl bk2 = pass("bookkeeping2", Kernel::queue_args, {{counters, Access::read_write, 0}, w(args, 2)});
  bk2.dispatch = Dispatch::single;
  PassId p3 = g.add_pass(bk2);
  PassDecl ind2 = ind;
  ind2.name = "indirect2";
  PassId p4 = g.add_pass(ind2);
  g.compile();
  ASSERT_EQ(g.order().size(), 5u);
  EXPECT_TRUE(has_barrier(g, p1, counters, p0, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(has_barrier(g, p2, args, p1, Barrier::Hazard::read_after_write));   // arguments written, then dispatched
  EXPECT_TRUE(has_barrier(g, p3, args, p2, Barrier::Hazard::write_after_read));   // rewritten after the dispatch read them
  EXPECT_TRUE(has_barrier(g, p4, args, p3, Barrier::Hazard::read_after_write));
  EXPECT_TRUE(g.used_as_indirect(args));
  EXPECT_EQ(g.buffer_at(2), args);
  EXPECT_EQ(g.use_at(p2, 2)->access, Access::indirect);
  EXPECT_EQ(g.use_at(p2, 7), nullptr);
  // An indirect dispatch needs its argument buffer, and a binding holds one buffer per pass.
  PassDecl bad = pass("bad", Kernel::intersect, {w(out)});
  bad.dispatch = Dispatch::indirect;
  EXPECT_THROW(g.add_pass(bad), Error);
  EXPECT_THROW(g.add_pass(pass("twice", Kernel::shade, {r(args, 3), w(out, 3)})), Error);
}

TEST(FrameGraph, CullsPassesNobodyReads) {
  FrameGraph g;
  BufferId a = g.add_buffer({"a", 4, 8, Lifetime::transient});
  BufferId unused = g.add_buffer({"unused", 4, 8, Lifetime::transient});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent});
  g.add_pass(pass("produce", Kernel::raygen, {w(a)}));
  PassId dead = g.add_pass(pass("dead", Kernel::raygen, {w(unused)}));
  g.add_pass(pass("consume", Kernel::shade, {r(a), w(out)}));
  g.compile();
  EXPECT_EQ(g.order().size(), 2u);
  EXPECT_TRUE(g.culled(dead));
}

TEST(FrameGraph, RejectsReadBeforeWriteAndDuplicateNames) {
  FrameGraph g;
  BufferId a = g.add_buffer({"a", 4, 8, Lifetime::transient});
  BufferId out = g.add_buffer({"out", 4, 8, Lifetime::persistent});
  g.add_pass(pass("consume", Kernel::shade, {r(a), w(out)}));
  EXPECT_THROW(g.compile(), Error);
  EXPECT_THROW(g.add_buffer({"a", 4, 8}), Error);
  EXPECT_THROW(g.add_pass(pass("consume", Kernel::shade, {r(a), w(out)})), Error);
  EXPECT_THROW(g.add_pass(pass("bad", Kernel::shade, {r(BufferId(99)), w(out)})), Error);
}

TEST(FramePlan, RenderGraphHasOneChainPerBounceWithItsBookkeeping) {
  FramePlanOptions o;
  o.tile_pixels = 1024;
  o.film_pixels = 4096;
  o.light_count = 2;
  o.bounces = 2;
  o.triangles = 10;
  o.materials = 1;
  RenderGraph rg = build_frame_graph(o);
  const FrameGraph& g = rg.graph;
  std::vector<std::string> names;
  for (PassId p : g.order()) names.push_back(g.pass(p).name);
  const std::vector<std::string> expect = {"raygen",       "queue_args.0", "intersect.0", "shade.0", "occlude.0",
                                           "queue_args.1", "intersect.1",  "shade.1",     "occlude.1", "queue_args.2",
                                           "intersect.2",  "shade.2",      "occlude.2"};
  EXPECT_EQ(names, expect);
  EXPECT_EQ(g.buffer(g.find_buffer("shadows")).capacity, 2048u);  // light_count slots per tile pixel
  EXPECT_EQ(g.buffer(g.find_buffer("film")).capacity, 4096u);     // the region's, not the tile's
  // Bounce 1 reads the queue bounce 0's shade wrote, and dispatches from the arguments its own
  // bookkeeping pass wrote.
  const PassId i1 = find_pass(g, "intersect.1"), s0 = find_pass(g, "shade.0"), q1 = find_pass(g, "queue_args.1");
  EXPECT_EQ(g.use_at(i1, gpu::RAIO_BIND_RAYS_IN)->buffer, g.find_buffer("rays.b"));
  EXPECT_EQ(g.use_at(s0, gpu::RAIO_BIND_RAYS_OUT)->buffer, g.find_buffer("rays.b"));
  EXPECT_EQ(g.use_at(s0, gpu::RAIO_BIND_COUNTERS)->access, Access::append);
  EXPECT_EQ(g.pass(i1).dispatch, Dispatch::indirect);
  EXPECT_TRUE(has_barrier(g, i1, g.find_buffer("dispatch"), q1, Barrier::Hazard::read_after_write));
  // The bookkeeping reads the count that bounce 0 appended to last (occlude tallies after shade).
  EXPECT_TRUE(has_barrier(g, q1, g.find_buffer("counters"), find_pass(g, "occlude.0"), Barrier::Hazard::read_after_write));
  EXPECT_EQ(g.pass(find_pass(g, "intersect.0")).dispatch, Dispatch::tile_pixels);
  EXPECT_EQ(g.use_at(find_pass(g, "shade.2"), gpu::RAIO_BIND_RAYS_OUT), nullptr);  // no queue after the last bounce
  EXPECT_EQ(g.use_at(find_pass(g, "shade.2"), gpu::RAIO_BIND_COUNTERS)->access, Access::read);
  const std::string text = g.to_text();
  EXPECT_NE(text.find("barrier RAW rays.b after shade.0"), std::string::npos) << text;
  EXPECT_NE(text.find("dispatches-from dispatch@13"), std::string::npos) << text;
  EXPECT_NE(text.find("appends counters@12"), std::string::npos) << text;
  EXPECT_NE(g.to_graphviz().find("digraph"), std::string::npos);
}

TEST(FramePlan, DepthLimitIsTheCounterBuffers) {
  FramePlanOptions o;
  o.tile_pixels = 64;
  o.light_count = 1;
  o.triangles = 1;
  o.materials = 1;
  o.bounces = gpu::RAIO_MAX_DEPTH;
  RenderGraph rg = build_frame_graph(o);
  EXPECT_EQ(rg.graph.buffer(rg.graph.find_buffer("dispatch")).capacity, gpu::RAIO_MAX_DEPTH + 1u);
  EXPECT_LE(gpu::RAIO_MAX_DEPTH + 1u, gpu::RAIO_MAX_TRACKED_BOUNCES);
  o.bounces = gpu::RAIO_MAX_DEPTH + 1;
  EXPECT_THROW(build_frame_graph(o), Error);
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
