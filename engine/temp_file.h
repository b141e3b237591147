// Files the renderer writes (images, --stats) go through a TempFile: created fresh beside the
// target under a name nobody can predict (O_CREAT | O_EXCL | O_NOFOLLOW, so a symbolic link
// planted there is never followed and no existing file is truncated), renamed onto the target
// only when complete, and removed otherwise: by the destructor, and by SIGINT, SIGTERM or
// SIGHUP arriving while it exists (the signal then takes its usual course).
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

namespace raio {

class TempFile {
 public:
  // A new file ".<target name>.<random>.<tag><target extension>" in target's folder. Throws
  // raio::Error(where = target) when it cannot be created.
  TempFile(const std::filesystem::path& target, const std::string& tag);
  ~TempFile();
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  // The open descriptor (write-only); -1 after release_fd(), commit() or discard().
  int fd() const { return fd_; }
  // Hands the descriptor to someone who will close it (e.g. fdopen); the file stays ours.
  int release_fd();
  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& target() const { return target_; }

  // Writes all of `size` bytes to fd(); throws raio::Error naming the target.
  void write_all(const void* data, std::size_t size);
  // Closes the file (if still open) and renames it onto the target; throws raio::Error
  // naming the target if either fails (the temporary is removed then).
  void commit();
  // Closes and removes the file now.
  void discard() noexcept;

 private:
  std::filesystem::path target_;
  std::filesystem::path path_;
  int fd_ = -1;
  int slot_ = -1;  // in the signal handler's list of files to remove
  bool done_ = false;
};

// Throws raio::Error(where = target) unless a file can be created in target's folder: the
// folder exists and is a folder, and creating (then removing) a TempFile there works, which
// catches read-only mounts, /proc and root-ignores-permissions cases alike.
void probe_folder(const std::filesystem::path& target);

// Installs the handlers that remove temporaries on SIGINT, SIGTERM and SIGHUP now (the first
// TempFile does it otherwise). A handler installed after this one and chaining to it (the
// apps' stop-on-Ctrl-C) runs first, so the temporaries outlive a graceful stop.
void install_temp_file_signal_handlers();

}  // namespace raio
