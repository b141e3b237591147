#include "tile_scheduler.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "error.h"
#include "tile_queue.h"

namespace raio {
namespace {

using Clock = std::chrono::steady_clock;
double ms_between(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }

std::string what_of(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::bad_alloc&) {
    return "out of memory";
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

}  // namespace

const char* balance_name(Balance b) { return b == Balance::slabs ? "slabs" : "guided"; }

Balance parse_balance(const std::string& t) {
  if (t == "guided") return Balance::guided;
  if (t == "slabs") return Balance::slabs;
  throw Error("--balance", "unknown balancing '" + t + "' (guided, slabs)");
}

TileScheduler::TileScheduler(std::vector<Backend*> devices, SchedulerOptions options) : options_(std::move(options)) {
  if (devices.empty()) throw Error("scheduler", "no device to render on");
  for (Backend* b : devices) {
    Slot s;
    s.backend = b;
    slots_.push_back(std::move(s));
  }
}

std::size_t TileScheduler::alive() const {
  return std::size_t(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return !s.failed; }));
}

std::size_t TileScheduler::tile_capacity(std::size_t i, std::uint32_t light_count, std::size_t region_pixels) const {
  const TileLimits l = slots_[i].backend->tile_limits(light_count);
  return std::max<std::size_t>(1, std::min({l.preferred_pixels, l.max_pixels, region_pixels}));
}

std::size_t TileScheduler::max_region_pixels(std::uint32_t light_count) const {
  std::size_t n = SIZE_MAX;
  for (const Slot& s : slots_)
    if (!s.failed) n = std::min(n, s.backend->tile_limits(light_count).max_film_pixels);
  return n;
}

void TileScheduler::begin(const FrameInput& in) {
  input_ = in;
  owned_.clear();
  const std::size_t region = in.host->region.pixels();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    if (s.failed) continue;
    try {
      s.limits = s.backend->tile_limits(in.fp.light_count);
      s.capacity = tile_capacity(i, in.fp.light_count, region);
      if (in.max_tile_pixels) s.capacity = std::min(s.capacity, in.max_tile_pixels);
      s.graph = in.graph(s.capacity, region);
      FrameSetup setup;
      setup.graph = &s.graph;
      setup.fp = in.fp;
      setup.camera = in.camera;
      setup.host = in.host;
      s.backend->begin_frame(setup);
    } catch (...) {
      s.failed = true;
      s.error = what_of(std::current_exception());
    }
  }
  if (alive() == 0) {
    std::string why;
    for (const Slot& s : slots_) why += (why.empty() ? "" : "; ") + s.backend->id() + ": " + s.error;
    throw Error("render", "no device could start the frame (" + why + ")");
  }
}

// One render() call: the queues, the device threads and what they report.
class TileScheduler::Run {
 public:
  Run(TileScheduler& s, std::uint32_t first, std::uint32_t samples, const std::function<void(double)>& progress)
      : s_(s), first_(first), samples_(samples), progress_(progress), affinity_(!s.owned_.empty()) {
    const std::size_t n = s_.slots_.size();
    out_.devices.resize(n);
    mine_.resize(n);
    for (std::size_t d = 0; d < n; ++d) {
      DeviceRun& r = out_.devices[d];
      r.id = s_.slots_[d].backend->id();
      r.name = s_.slots_[d].backend->name();
      r.device = s_.slots_[d].backend->device();
      r.failed = s_.slots_[d].failed;
      r.error = s_.slots_[d].error;
    }
    const PixelRect region = s_.input_.host->region;
    total_ = std::uint64_t(region.pixels()) * samples;
    pending_ = region.pixels();
    if (affinity_) {
      // Each tile starts in the pool of the device holding its sums; a dead device's tiles
      // are left for the others to steal.
      pools_.resize(n);
      for (const Owned& o : s_.owned_) pools_[o.device].push_back(o.tile);
    } else if (s_.options_.balance == Balance::slabs && s_.alive() > 1) {
      pools_.resize(n);
      cut_slabs(region);
    } else {
      pools_.resize(1);
      pools_[0].push_back(region);
    }
  }

  RenderRun go() {
    const auto t0 = Clock::now();
    start_ = t0;
    std::vector<std::size_t> live;
    for (std::size_t d = 0; d < s_.slots_.size(); ++d)
      if (!s_.slots_[d].failed) live.push_back(d);
    if (s_.options_.wait_for_ready && live.size() > 1)
      for (std::size_t d : live)  // every device in the deal from its first tile (faults land where asked)
        while (!s_.slots_[d].backend->ready()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (s_.options_.random_deal) {
      random_deal(live);
    } else if (live.size() == 1) {
      device_loop(live[0]);
    } else {
      std::vector<std::thread> threads;
      for (std::size_t d : live) threads.emplace_back([this, d] { device_loop(d); });
      for (auto& t : threads) t.join();
    }
    out_.ms = ms_between(t0, Clock::now());
    for (std::size_t d : live) {
      DeviceRun& r = out_.devices[d];
      r.idle_ms = std::max(0.0, out_.ms - r.busy_ms);
      r.failed = s_.slots_[d].failed;
      r.error = s_.slots_[d].error;
    }
    if (pending_ > 0) {
      std::string why;
      for (const Slot& sl : s_.slots_) why += (why.empty() ? "" : "; ") + sl.backend->id() + ": " + sl.error;
      throw Error("render", "every device failed (" + why + ")");
    }
    s_.owned_ = std::move(done_);
    out_.tiles = s_.owned_.size();
    return std::move(out_);
  }

 private:
  // Bands of rows in proportion to the devices' measured speeds (equal before any is known).
  void cut_slabs(const PixelRect& region) {
    std::vector<std::size_t> live;
    double sum = 0.0;
    bool known = true;
    for (std::size_t d = 0; d < s_.slots_.size(); ++d)
      if (!s_.slots_[d].failed) {
        live.push_back(d);
        sum += s_.slots_[d].rate;
        known = known && s_.slots_[d].rate > 0.0;
      }
    std::uint32_t y = region.y;
    double acc = 0.0;
    for (std::size_t k = 0; k < live.size(); ++k) {
      acc += known ? s_.slots_[live[k]].rate / sum : 1.0 / double(live.size());
      std::uint32_t end = k + 1 == live.size() ? region.y + region.h
                                               : region.y + (std::uint32_t(acc * region.h + 0.5) & ~1u);
      end = std::clamp(end, y, region.y + region.h);
      pools_[live[k]].push_back({region.x, y, region.w, end - y});
      y = end;
    }
  }

  // About half of d's speed-weighted share of the work not yet taken. Under the lock.
  std::size_t guided_target(std::size_t d) const {
    const Slot& me = s_.slots_[d];
    const std::size_t cap = cap_of(d);
    std::size_t alive = 0;
    double sum = 0.0;
    bool known = true;
    for (const Slot& sl : s_.slots_)
      if (!sl.failed) {
        ++alive;
        sum += sl.rate;
        known = known && sl.rate > 0.0;
      }
    if (alive <= 1) return cap;
    std::size_t remaining = 0;
    for (const TilePool& p : pools_) remaining += p.pixels();
    const double share = known ? me.rate / sum : 1.0 / double(alive);
    const auto target = std::size_t(double(remaining) * share / 2.0);
    return std::clamp<std::size_t>(target, std::min(me.limits.min_pixels, cap), cap);
  }

  std::size_t cap_of(std::size_t d) const { return s_.slots_[d].capacity; }

  // True when d, not the fastest live device, would still be busy with a tile of `pixels`
  // after the live devices together could have finished all the work not yet taken: it sits
  // the rest of the frame out, so the last tiles go to the faster ones and no fast device
  // waits for a slow one's big tile. (Its minimum tile keeps it from shrinking tiles until
  // their fixed cost dominates; this rule stops it instead.) Under the lock.
  bool better_left(std::size_t d, std::size_t pixels) const {
    const Slot& me = s_.slots_[d];
    double sum = 0.0, fastest = 0.0;
    for (const Slot& sl : s_.slots_) {
      if (sl.failed) continue;
      if (sl.rate <= 0.0) return false;  // speeds not known yet
      sum += sl.rate;
      fastest = std::max(fastest, sl.rate);
    }
    if (me.rate >= fastest) return false;
    std::size_t remaining = 0;
    for (const TilePool& p : pools_) remaining += p.pixels();
    const double mine = double(std::min(pixels, remaining)) * samples_ / me.rate;
    const double together = double(remaining) * samples_ / sum;
    return mine > together;
  }

  // The next tile for d, and the device whose film held its sums. Under the lock.
  bool take(std::size_t d, PixelRect& t, std::size_t& from) {
    const std::size_t cap = cap_of(d);
    if (pools_.size() == 1) {
      if (pools_[0].empty()) return false;
      const std::size_t target = guided_target(d);
      if (better_left(d, target)) return false;
      t = pools_[0].take_front(target, cap);
      from = d;
      return true;
    }
    if (!pools_[d].empty() && !s_.slots_[d].failed) {
      t = pools_[d].take_front(affinity_ ? cap : s_.slots_[d].limits.preferred_pixels, cap);
      from = d;
      return true;
    }
    // Steal from the end of the pool with the most work left.
    std::size_t victim = pools_.size();
    for (std::size_t v = 0; v < pools_.size(); ++v)
      if (v != d && !pools_[v].empty() && (victim == pools_.size() || pools_[v].pixels() > pools_[victim].pixels()))
        victim = v;
    if (victim == pools_.size()) return false;
    const std::size_t target = guided_target(d);
    if (better_left(d, target)) return false;
    t = pools_[victim].take_back(target, cap);
    from = victim;
    return true;
  }

  // d is out: its tiles go back for the others. Under the lock.
  void fail(std::size_t d, const std::vector<PixelRect>& tiles, const std::string& why) {
    Slot& me = s_.slots_[d];
    me.failed = true;
    me.error = why;
    TilePool& back = pools_.size() == 1 ? pools_[0] : pools_[d];
    for (const PixelRect& t : tiles) {
      if (!affinity_) {
        // The first call's films start at zero: whoever renders the tile again starts from
        // zero too, even a device working in the host film this one may have written to.
        HostFilm& h = *s_.input_.host;
        for (std::uint32_t y = t.y; y < t.y + t.h; ++y) {
          std::fill_n(h.sums.begin() + std::ptrdiff_t(h.index(t.x, y)), t.w, glm::vec4(0.0f));
          if (!h.aov.empty()) std::fill_n(h.aov.begin() + std::ptrdiff_t(h.index(t.x, y)), t.w, gpu::AovItem{});
        }
      }
      back.push_back(t);
    }
    if (affinity_ && me.backend->film_in_host_memory()) out_.host_film_damaged = true;
    cv_.notify_all();
  }

  void maybe_inject(std::size_t d, bool resolving) {
    Slot& me = s_.slots_[d];
    for (const FaultInjection& f : s_.options_.faults) {
      if (f.device != me.backend->id()) continue;
      if (resolving && f.at_resolve && !me.resolve_done) throw Error(f.device, "injected fault at resolve");
      if (!resolving && !f.at_resolve && me.tiles_done == f.after_tiles)
        throw Error(f.device, "injected fault after " + std::to_string(f.after_tiles) + " tiles");
    }
  }

  // The test dealer: tiles of random sizes to random live devices, one at a time, each
  // device resolving its tiles at the end (faults handled as in device_loop).
  void random_deal(const std::vector<std::size_t>& devices) {
    std::uint64_t state = s_.options_.random_deal;
    auto next = [&](std::uint64_t n) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return (state >> 33) % n;
    };
    std::vector<Transfers> before;
    for (std::size_t d : devices) before.push_back(s_.slots_[d].backend->transfers());
    for (;;) {
      std::vector<std::size_t> live;
      for (std::size_t d : devices)
        if (!s_.slots_[d].failed) live.push_back(d);
      if (live.empty()) break;
      std::size_t pool = pools_.size();
      for (std::size_t p = 0; p < pools_.size(); ++p)
        if (!pools_[p].empty()) pool = p;
      if (pool == pools_.size()) {
        // Every tile is rendered: each device resolves what it holds.
        bool failed = false;
        for (std::size_t d : live) {
          std::vector<PixelRect> tiles = std::move(mine_[d]);
          mine_[d].clear();
          if (tiles.empty()) continue;
          try {
            maybe_inject(d, true);
            s_.slots_[d].backend->resolve(tiles);
            s_.slots_[d].resolve_done = true;
            for (const PixelRect& t : tiles) {
              pending_ -= t.pixels();
              out_.devices[d].resolved_pixels += t.pixels();
              done_.push_back({t, d});
            }
          } catch (...) {
            fail(d, tiles, what_of(std::current_exception()));
            failed = true;
          }
        }
        if (!failed) break;
        continue;
      }
      const std::size_t d = live[next(live.size())];
      const std::size_t cap = cap_of(d);
      PixelRect t = pools_[pool].take_front(1 + next(cap), cap);
      const bool upload = affinity_ && pool != d && !s_.slots_[d].backend->film_in_host_memory();
      std::vector<PassTime> times;
      try {
        maybe_inject(d, false);
        if (upload) s_.slots_[d].backend->upload({&t, 1});
        s_.slots_[d].backend->render_tiles({&t, 1}, first_, samples_, times);
      } catch (...) {
        std::vector<PixelRect> back = std::move(mine_[d]);
        mine_[d].clear();
        back.push_back(t);
        fail(d, back, what_of(std::current_exception()));
        continue;
      }
      ++s_.slots_[d].tiles_done;
      mine_[d].push_back(t);
      DeviceRun& rep = out_.devices[d];
      ++rep.tiles;
      rep.pixels += t.pixels();
      add_pass_times(rep.passes, times);
      rep.log.push_back({t, first_, samples_, 0.0, 0.0, std::move(times)});
    }
    for (std::size_t k = 0; k < devices.size(); ++k) {
      const Transfers after = s_.slots_[devices[k]].backend->transfers();
      out_.devices[devices[k]].transfers = {after.to_host - before[k].to_host, after.to_device - before[k].to_device};
    }
  }

  void device_loop(std::size_t d) {
    Slot& me = s_.slots_[d];
    Backend& b = *me.backend;
    DeviceRun& rep = out_.devices[d];
    const Transfers before = b.transfers();
    std::vector<PixelRect>& mine = mine_[d];
    auto on_work = [this](std::uint64_t n) {
      const std::uint64_t now = done_work_ += n;
      if (!progress_) return;
      std::lock_guard<std::mutex> lock(progress_mutex_);
      progress_(total_ ? double(now) / double(total_) : 1.0);
    };
    std::unique_lock<std::mutex> lk(m_);
    while (!me.failed) {
      if (!b.ready() && s_.alive() > 1 && mine.empty()) {
        // Still compiling its kernels: the others take the tiles meanwhile, and if they finish
        // the frame first this device sits it out rather than hold it up.
        if (pending_ == 0) break;
        cv_.wait_for(lk, std::chrono::milliseconds(2));
        continue;
      }
      PixelRect t;
      std::size_t from = d;
      if (take(d, t, from)) {
        const bool upload = affinity_ && from != d && !b.film_in_host_memory();
        lk.unlock();
        const auto t0 = Clock::now();
        std::vector<PassTime> times;
        try {
          maybe_inject(d, false);
          if (upload) b.upload({&t, 1});
          b.render_tiles({&t, 1}, first_, samples_, times, on_work);
        } catch (...) {
          const std::string why = what_of(std::current_exception());
          lk.lock();
          std::vector<PixelRect> back = mine;
          back.push_back(t);
          mine.clear();
          fail(d, back, why);
          break;
        }
        const auto t1 = Clock::now();
        const double ms = ms_between(t0, t1);
        lk.lock();
        ++me.tiles_done;
        const double r = double(t.pixels()) * samples_ / std::max(ms, 1e-3);
        me.rate = me.rate > 0.0 ? 0.5 * me.rate + 0.5 * r : r;
        mine.push_back(t);
        ++rep.tiles;
        rep.pixels += t.pixels();
        rep.busy_ms += ms;
        add_pass_times(rep.passes, times);
        rep.log.push_back({t, first_, samples_, ms_between(start_, t0), ms, std::move(times)});
        continue;
      }
      if (!mine.empty()) {
        std::vector<PixelRect> tiles = std::move(mine);
        mine.clear();
        lk.unlock();
        const auto t0 = Clock::now();
        try {
          maybe_inject(d, true);
          b.resolve(tiles);
        } catch (...) {
          const std::string why = what_of(std::current_exception());
          lk.lock();
          fail(d, tiles, why);
          break;
        }
        const double ms = ms_between(t0, Clock::now());
        lk.lock();
        me.resolve_done = true;
        rep.busy_ms += ms;
        for (const PixelRect& t : tiles) {
          pending_ -= t.pixels();
          rep.resolved_pixels += t.pixels();
          done_.push_back({t, d});
        }
        cv_.notify_all();
        continue;
      }
      if (pending_ == 0) break;
      // Nothing to take: the others are finishing, or one fails and its tiles come back.
      cv_.wait(lk);
    }
    lk.unlock();
    const Transfers after = b.transfers();
    rep.transfers.to_host = after.to_host - before.to_host;
    rep.transfers.to_device = after.to_device - before.to_device;
  }

  TileScheduler& s_;
  const std::uint32_t first_, samples_;
  const std::function<void(double)>& progress_;
  const bool affinity_;
  std::mutex m_, progress_mutex_;
  std::condition_variable cv_;
  std::vector<TilePool> pools_;
  std::vector<std::vector<PixelRect>> mine_;  // rendered, not yet resolved, per device
  std::vector<Owned> done_;
  std::size_t pending_ = 0;  // region pixels not yet resolved
  std::uint64_t total_ = 0;
  std::atomic<std::uint64_t> done_work_{0};
  Clock::time_point start_;
  RenderRun out_;
};

RenderRun TileScheduler::render(std::uint32_t first_sample, std::uint32_t samples,
                                const std::function<void(double)>& progress) {
  if (!input_.host) throw Error("scheduler", "render() before begin()");
  if (alive() == 0) throw Error("render", "every device has failed");
  Run run(*this, first_sample, samples, progress);
  return run.go();
}

}  // namespace raio
