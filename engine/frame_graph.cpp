#include "frame_graph.h"

#include <algorithm>
#include <set>
#include <sstream>

#include "error.h"

namespace raio {

const char* kernel_name(Kernel k) {
  switch (k) {
    case Kernel::fill_x: return "fill_x";
    case Kernel::fill_y: return "fill_y";
    case Kernel::raygen: return "raygen";
    case Kernel::shade_direction: return "shade_direction";
    case Kernel::intersect: return "intersect";
    case Kernel::shade: return "shade";
    case Kernel::occlude: return "occlude";
  }
  return "?";
}

BufferId FrameGraph::add_buffer(BufferDecl decl) {
  if (decl.name.empty() || find_buffer(decl.name) != kNoBuffer)
    throw Error("frame graph", "buffer name '" + decl.name + "' is empty or used twice");
  buffers_.push_back(std::move(decl));
  compiled_ = false;
  return static_cast<BufferId>(buffers_.size() - 1);
}

PassId FrameGraph::add_pass(PassDecl decl) {
  for (const auto& p : passes_)
    if (p.name == decl.name) throw Error("frame graph", "pass name '" + decl.name + "' used twice");
  auto check = [&](BufferId b) {
    if (b >= buffers_.size())
      throw Error("frame graph", "pass '" + decl.name + "' names an undeclared buffer");
  };
  for (BufferId b : decl.reads) check(b);
  for (BufferId b : decl.writes) check(b);
  if (decl.items_from != kNoBuffer) check(decl.items_from);
  passes_.push_back(std::move(decl));
  compiled_ = false;
  return static_cast<PassId>(passes_.size() - 1);
}

BufferId FrameGraph::find_buffer(const std::string& name) const {
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    if (buffers_[i].name == name) return static_cast<BufferId>(i);
  return kNoBuffer;
}

void FrameGraph::compile() {
  const std::size_t np = passes_.size();
  // Cull backwards: a pass lives if it writes a persistent buffer or something a live later
  // pass reads.
  culled_.assign(np, true);
  std::set<BufferId> needed;
  for (std::size_t i = np; i-- > 0;) {
    const PassDecl& p = passes_[i];
    bool live = false;
    for (BufferId w : p.writes)
      if (buffers_[w].lifetime == Lifetime::persistent || needed.count(w)) live = true;
    if (!live) continue;
    culled_[i] = false;
    for (BufferId r : p.reads) needed.insert(r);
    if (p.items_from != kNoBuffer) needed.insert(p.items_from);
  }

  // A transient buffer must be written before it is read, or the frame reads garbage.
  std::vector<bool> written(buffers_.size(), false);
  order_.clear();
  for (std::size_t i = 0; i < np; ++i) {
    if (culled_[i]) continue;
    const PassDecl& p = passes_[i];
    auto reads = p.reads;
    if (p.items_from != kNoBuffer) reads.push_back(p.items_from);
    for (BufferId r : reads)
      if (buffers_[r].lifetime == Lifetime::transient && !written[r])
        throw Error("frame graph", "pass '" + p.name + "' reads '" + buffers_[r].name +
                                       "' before any pass writes it");
    for (BufferId w : p.writes) written[w] = true;
    order_.push_back(static_cast<PassId>(i));
  }

  // Barriers: against the last writer for every access, and against readers since that write
  // for every write.
  barriers_.assign(np, {});
  lifetimes_.assign(buffers_.size(), {0, 0});
  std::vector<long> last_writer(buffers_.size(), -1);
  std::vector<std::vector<PassId>> readers_since(buffers_.size());
  std::vector<bool> touched(buffers_.size(), false);
  for (std::size_t pos = 0; pos < order_.size(); ++pos) {
    PassId pid = order_[pos];
    const PassDecl& p = passes_[pid];
    std::vector<Barrier>& out = barriers_[pid];
    auto add = [&](BufferId b, PassId producer, Barrier::Hazard h) {
      for (const auto& e : out)
        if (e.buffer == b && e.producer == producer && e.hazard == h) return;
      out.push_back({b, producer, h});
    };
    auto reads = p.reads;
    if (p.items_from != kNoBuffer) reads.push_back(p.items_from);
    for (BufferId r : reads)
      if (last_writer[r] >= 0) add(r, static_cast<PassId>(last_writer[r]), Barrier::Hazard::read_after_write);
    for (BufferId w : p.writes) {
      bool also_read = std::find(reads.begin(), reads.end(), w) != reads.end();
      for (PassId reader : readers_since[w])
        if (reader != pid) add(w, reader, Barrier::Hazard::write_after_read);
      if (last_writer[w] >= 0 && !also_read)
        add(w, static_cast<PassId>(last_writer[w]), Barrier::Hazard::write_after_write);
    }
    for (BufferId r : reads) readers_since[r].push_back(pid);
    for (BufferId w : p.writes) {
      last_writer[w] = pid;
      readers_since[w].clear();
    }
    auto touch = [&](BufferId b) {
      if (!touched[b]) lifetimes_[b].first = pos;
      touched[b] = true;
      lifetimes_[b].second = pos;
    };
    for (BufferId r : reads) touch(r);
    for (BufferId w : p.writes) touch(w);
  }
  compiled_ = true;
}

std::size_t FrameGraph::bytes_per_item(PassId p) const {
  std::size_t bytes = 0;
  for (BufferId b : passes_[p].reads)
    if (buffers_[b].lifetime == Lifetime::transient) bytes += buffers_[b].element_size;
  for (BufferId b : passes_[p].writes) bytes += buffers_[b].element_size;
  return bytes;
}

namespace {
const char* hazard_name(Barrier::Hazard h) {
  switch (h) {
    case Barrier::Hazard::read_after_write: return "RAW";
    case Barrier::Hazard::write_after_read: return "WAR";
    case Barrier::Hazard::write_after_write: return "WAW";
  }
  return "?";
}
}  // namespace

std::string FrameGraph::to_text() const {
  std::ostringstream os;
  os << "frame graph: " << order_.size() << " passes, " << buffers_.size() << " buffers\n";
  for (std::size_t i = 0; i < buffers_.size(); ++i) {
    const auto& b = buffers_[i];
    os << "  buffer " << b.name << " : " << b.element_size << " B x " << b.capacity
       << (b.lifetime == Lifetime::persistent ? " (persistent)" : " (transient)")
       << (b.counted ? " [counted queue]" : "");
    if (b.lifetime == Lifetime::transient)
      os << " live passes " << lifetimes_[i].first << ".." << lifetimes_[i].second;
    os << "\n";
  }
  for (std::size_t pos = 0; pos < order_.size(); ++pos) {
    const PassDecl& p = passes_[order_[pos]];
    for (const auto& br : barriers_[order_[pos]])
      os << "    barrier " << hazard_name(br.hazard) << " " << buffers_[br.buffer].name << " after "
         << passes_[br.producer].name << "\n";
    os << "  " << pos << ". " << p.name << " [" << kernel_name(p.kernel) << "]";
    os << " reads";
    for (BufferId r : p.reads) os << " " << buffers_[r].name;
    os << " writes";
    for (BufferId w : p.writes) os << " " << buffers_[w].name;
    if (p.items_from != kNoBuffer) os << " items=count(" << buffers_[p.items_from].name << ")";
    os << "\n";
  }
  for (std::size_t i = 0; i < passes_.size(); ++i)
    if (culled_.size() == passes_.size() && culled_[i]) os << "  culled " << passes_[i].name << "\n";
  return os.str();
}

std::string FrameGraph::to_graphviz() const {
  std::ostringstream os;
  os << "digraph frame {\n  rankdir=LR;\n  node [fontname=\"Helvetica\"];\n";
  for (std::size_t i = 0; i < buffers_.size(); ++i)
    os << "  b" << i << " [shape=note,label=\"" << buffers_[i].name << "\\n" << buffers_[i].element_size
       << " B x " << buffers_[i].capacity << "\"];\n";
  for (PassId pid : order_) {
    const PassDecl& p = passes_[pid];
    os << "  p" << pid << " [shape=box,style=filled,fillcolor=\"#dde8ff\",label=\"" << p.name << "\"];\n";
    for (BufferId r : p.reads) os << "  b" << r << " -> p" << pid << ";\n";
    for (BufferId w : p.writes) os << "  p" << pid << " -> b" << w << ";\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace raio
