#include "temp_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <random>

#include "error.h"

namespace raio {
namespace fs = std::filesystem;

namespace {

// What the signal handler may touch: fixed storage and atomics only (no allocation, no locks).
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  std::atomic<bool> used{false};
  char path[kPathMax]{};
};
std::array<Slot, kSlots> g_slots;
constexpr std::array<int, 3> kSignals = {SIGINT, SIGTERM, SIGHUP};
struct sigaction g_previous[kSignals.size()];
bool g_installed[kSignals.size()] = {};

void remove_temp_files_and_reraise(int sig) {
  for (Slot& s : g_slots)
    if (s.used.load(std::memory_order_acquire)) ::unlink(s.path);
  for (std::size_t i = 0; i < kSignals.size(); ++i)
    if (kSignals[i] == sig && g_installed[i]) ::sigaction(sig, &g_previous[i], nullptr);
  // The previous disposition (normally: terminate) now handles the signal as if we were not here.
  ::raise(sig);
}

void install_handlers_once() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (std::size_t i = 0; i < kSignals.size(); ++i) {
      struct sigaction now {};
      if (::sigaction(kSignals[i], nullptr, &now) != 0) continue;
      // An ignored signal (nohup) stays ignored: the process would go on writing the file.
      if (now.sa_handler == SIG_IGN) continue;
      struct sigaction mine {};
      mine.sa_handler = remove_temp_files_and_reraise;
      sigemptyset(&mine.sa_mask);
      for (int s : kSignals) sigaddset(&mine.sa_mask, s);
      mine.sa_flags = SA_RESETHAND;
      g_previous[i] = now;
      g_installed[i] = ::sigaction(kSignals[i], &mine, nullptr) == 0;
    }
  });
}

int claim_slot(const std::string& path) {
  if (path.size() >= kPathMax) return -1;
  install_handlers_once();
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  for (int i = 0; i < kSlots; ++i) {
    Slot& s = g_slots[std::size_t(i)];
    if (s.used.load(std::memory_order_relaxed)) continue;
    std::memcpy(s.path, path.c_str(), path.size() + 1);
    s.used.store(true, std::memory_order_release);
    return i;
  }
  return -1;  // more than kSlots files at once: still removed by the destructor, not on a signal
}

void release_slot(int slot) {
  if (slot >= 0) g_slots[std::size_t(slot)].used.store(false, std::memory_order_release);
}

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

void install_temp_file_signal_handlers() { install_handlers_once(); }

TempFile::TempFile(const fs::path& target, const std::string& tag) : target_(target) {
  const std::string where = target.string();
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::random_device rd;
  std::mt19937_64 gen((std::uint64_t(rd()) << 32) ^ rd() ^ std::uint64_t(::getpid()));
  int err = 0;
  for (int attempt = 0; attempt < 64; ++attempt) {
    char suffix[24];
    std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(gen()));
    const fs::path p = dir / ("." + target.filename().string() + "." + suffix + "." + tag + target.extension().string());
    // 0666 less the umask, like any file the user creates (mkstemp would give 0600).
    const int fd = ::open(p.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) {
      fd_ = fd;
      path_ = p;
      slot_ = claim_slot(p.string());
      return;
    }
    err = errno;
    if (err != EEXIST) break;
  }
  throw Error(where, "cannot create files in folder '" + dir.string() + "': " + errno_text(err));
}

TempFile::~TempFile() { discard(); }

int TempFile::release_fd() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void TempFile::write_all(const void* data, std::size_t size) {
  const auto* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw Error(target_.string(), "write failed: " + errno_text(n < 0 ? errno : ENOSPC));
    p += n;
    size -= std::size_t(n);
  }
}

void TempFile::commit() {
  const std::string where = target_.string();
  if (fd_ >= 0 && ::close(release_fd()) != 0) {
    const int e = errno;
    discard();
    throw Error(where, "write failed: " + errno_text(e));
  }
  if (::rename(path_.c_str(), target_.c_str()) != 0) {
    const int e = errno;
    discard();
    throw Error(where, "cannot rename the finished file into place: " + errno_text(e));
  }
  release_slot(slot_);
  slot_ = -1;
  done_ = true;
}

void TempFile::discard() noexcept {
  if (fd_ >= 0) ::close(release_fd());
  if (!done_ && !path_.empty()) ::unlink(path_.c_str());
  release_slot(slot_);
  slot_ = -1;
  done_ = true;
}

void probe_folder(const fs::path& target) {
  const std::string where = target.string();
  fs::path dir = target.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (!fs::exists(st)) throw Error(where, "output folder '" + dir.string() + "' does not exist");
  if (!fs::is_directory(st)) throw Error(where, "'" + dir.string() + "' is not a folder");
  if (::access(dir.c_str(), W_OK) != 0) throw Error(where, "output folder '" + dir.string() + "' is not writable");
  if (fs::is_directory(target, ec)) throw Error(where, "is a folder");
  TempFile probe(target, "probe");
  probe.discard();
}

}  // namespace raio
