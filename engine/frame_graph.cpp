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
    case Kernel::queue_args: return "queue_args";
    case Kernel::intersect: return "intersect";
    case Kernel::shade: return "shade";
    case Kernel::occlude: return "occlude";
  }
  return "?";
}

const char* access_name(Access a) {
  switch (a) {
    case Access::read: return "reads";
    case Access::write: return "writes";
    case Access::read_write: return "updates";
    case Access::append: return "appends";
    case Access::indirect: return "dispatches-from";
  }
  return "?";
}

bool reads(Access a) { return a != Access::write; }
bool writes(Access a) { return a == Access::write || a == Access::read_write || a == Access::append; }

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
  bool indirect = false;
  for (std::size_t i = 0; i < decl.uses.size(); ++i) {
    const Use& u = decl.uses[i];
    if (u.buffer >= buffers_.size())
      throw Error("frame graph", "pass '" + decl.name + "' names an undeclared buffer");
    for (std::size_t j = 0; j < i; ++j)
      if (decl.uses[j].binding == u.binding)
        throw Error("frame graph", "pass '" + decl.name + "' binds two buffers at binding " + std::to_string(u.binding));
    indirect |= u.access == Access::indirect;
  }
  if ((decl.dispatch == Dispatch::indirect) != indirect)
    throw Error("frame graph", "pass '" + decl.name + "': an indirect dispatch needs exactly an indirect-argument buffer");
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
    for (const Use& u : p.uses)
      if (writes(u.access) && (buffers_[u.buffer].lifetime == Lifetime::persistent || needed.count(u.buffer))) live = true;
    if (!live) continue;
    culled_[i] = false;
    for (const Use& u : p.uses)
      if (reads(u.access)) needed.insert(u.buffer);
  }

  // A transient buffer must be written before it is read, or the frame reads garbage.
  std::vector<bool> written(buffers_.size(), false);
  order_.clear();
  for (std::size_t i = 0; i < np; ++i) {
    if (culled_[i]) continue;
    const PassDecl& p = passes_[i];
    for (const Use& u : p.uses) {
      const BufferDecl& b = buffers_[u.buffer];
      if (reads(u.access) && u.access != Access::append && b.lifetime == Lifetime::transient && !b.zeroed &&
          !written[u.buffer])
        throw Error("frame graph", "pass '" + p.name + "' reads '" + b.name + "' before any pass writes it");
    }
    for (const Use& u : p.uses)
      if (writes(u.access)) written[u.buffer] = true;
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
    for (const Use& u : p.uses)
      if (reads(u.access) && last_writer[u.buffer] >= 0)
        add(u.buffer, static_cast<PassId>(last_writer[u.buffer]), Barrier::Hazard::read_after_write);
    for (const Use& u : p.uses) {
      if (!writes(u.access)) continue;
      for (PassId reader : readers_since[u.buffer])
        if (reader != pid) add(u.buffer, reader, Barrier::Hazard::write_after_read);
      if (last_writer[u.buffer] >= 0 && !reads(u.access))
        add(u.buffer, static_cast<PassId>(last_writer[u.buffer]), Barrier::Hazard::write_after_write);
    }
    for (const Use& u : p.uses)
      if (reads(u.access)) readers_since[u.buffer].push_back(pid);
    for (const Use& u : p.uses)
      if (writes(u.access)) {
        last_writer[u.buffer] = pid;
        readers_since[u.buffer].clear();
      }
    for (const Use& u : p.uses) {
      if (!touched[u.buffer]) lifetimes_[u.buffer].first = pos;
      touched[u.buffer] = true;
      lifetimes_[u.buffer].second = pos;
    }
  }
  compiled_ = true;
}

std::size_t FrameGraph::bytes_per_item(PassId p) const {
  std::size_t bytes = 0;
  for (const Use& u : passes_[p].uses) {
    const BufferDecl& b = buffers_[u.buffer];
    if (b.zeroed || u.access == Access::indirect) continue;  // bookkeeping, not per item
    if (reads(u.access) && b.lifetime == Lifetime::transient) bytes += b.element_size;
    if (writes(u.access)) bytes += b.element_size;
  }
  return bytes;
}

const Use* FrameGraph::use_at(PassId p, std::uint32_t binding) const {
  for (const Use& u : passes_[p].uses)
    if (u.binding == binding) return &u;
  return nullptr;
}

BufferId FrameGraph::buffer_at(std::uint32_t binding) const {
  for (PassId p : order_)
    if (const Use* u = use_at(p, binding)) return u->buffer;
  return kNoBuffer;
}

bool FrameGraph::read_by_any(BufferId b) const {
  for (PassId p : order_)
    for (const Use& u : passes_[p].uses)
      if (u.buffer == b && reads(u.access) && u.access != Access::indirect) return true;
  return false;
}

bool FrameGraph::used_as_indirect(BufferId b) const {
  for (PassId p : order_)
    for (const Use& u : passes_[p].uses)
      if (u.buffer == b && u.access == Access::indirect) return true;
  return false;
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
       << (b.lifetime == Lifetime::persistent ? " (persistent)" : " (transient)") << (b.zeroed ? " [zeroed per tile]" : "");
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
    for (Access a : {Access::read, Access::read_write, Access::write, Access::append, Access::indirect}) {
      bool first = true;
      for (const Use& u : p.uses) {
        if (u.access != a) continue;
        os << (first ? std::string(" ") + access_name(a) : std::string()) << " " << buffers_[u.buffer].name << "@" << u.binding;
        first = false;
      }
    }
    switch (p.dispatch) {
      case Dispatch::tile_pixels: os << " dispatch=tile_pixels"; break;
      case Dispatch::single: os << " dispatch=1"; break;
      case Dispatch::indirect: os << " dispatch=indirect[" << p.bounce << "]"; break;
    }
    if (p.items_word >= 0) os << " items=word " << p.items_word;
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
    for (const Use& u : p.uses) {
      if (reads(u.access)) os << "  b" << u.buffer << " -> p" << pid << (u.access == Access::indirect ? " [style=dashed]" : "") << ";\n";
      if (writes(u.access)) os << "  p" << pid << " -> b" << u.buffer << ";\n";
    }
  }
  os << "}\n";
  return os.str();
}

}  // namespace raio
