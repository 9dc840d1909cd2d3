#pragma once
/// @file Output files that appear complete or not at all. The content is written to a temporary
/// file in the target's folder (so that the final rename(2) stays on one file system and is
/// atomic) and renamed over the target only when everything was written: a run that fails or is
/// killed half-way leaves the previous file, or none, never a truncated one. Header-only, like the
/// other shared vocabulary headers; every module that writes a file uses it.

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>

namespace dodeca {

/// One output file in the making. Write through stream() (or let a library write temp_path()),
/// then commit(); the destructor removes the temporary file of an uncommitted one.
class AtomicFile {
 public:
  /// Creates the temporary file `<folder>/.<name>.tmp-<pid>-<n>` (mode 0666 minus the umask, like
  /// a plain ofstream). `open_stream` false: the caller writes temp_path() itself (cairo).
  explicit AtomicFile(std::filesystem::path target, bool open_stream = true) : target_(std::move(target)) {
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path dir = target_.has_parent_path() ? target_.parent_path() : std::filesystem::path(".");
    for (int attempt = 0; attempt < 100 && temp_.empty(); ++attempt) {
      std::string name = ".";  // appended piecewise: "." + string trips GCC 12's -Wrestrict
      name += target_.filename().string();
      name += ".tmp-";
      name += std::to_string(::getpid());
      name += "-";
      name += std::to_string(counter.fetch_add(1));
      const std::filesystem::path t = dir / name;
      const int fd = ::open(t.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd >= 0) {
        ::close(fd);
        temp_ = t;
      } else if (errno != EEXIST) {
        break;
      }
    }
    if (!temp_.empty() && open_stream) stream_.open(temp_, std::ios::binary | std::ios::trunc);
    if (temp_.empty() || (open_stream && !stream_)) stream_.setstate(std::ios::failbit);
  }
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile() { discard(); }

  /// False when the temporary file could not be created (folder missing or not writable).
  [[nodiscard]] bool ok() const noexcept { return !temp_.empty() && !stream_.fail(); }
  [[nodiscard]] std::ofstream& stream() noexcept { return stream_; }
  [[nodiscard]] const std::filesystem::path& temp_path() const noexcept { return temp_; }
  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }

  /// Flushes, closes and renames the temporary file over the target. False (and the target left
  /// as it was) when a write failed or the rename did.
  [[nodiscard]] bool commit() {
    if (temp_.empty() || committed_) return committed_;
    if (stream_.is_open()) stream_.close();
    if (stream_.fail()) return discard(), false;
    std::error_code ec;
    std::filesystem::rename(temp_, target_, ec);
    if (ec) return discard(), false;
    committed_ = true;
    return true;
  }

  /// Removes the temporary file (nothing is written to the target).
  void discard() noexcept {
    if (committed_ || temp_.empty()) return;
    if (stream_.is_open()) stream_.close();
    std::error_code ec;
    std::filesystem::remove(temp_, ec);
    temp_.clear();
  }

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream stream_;
  bool committed_ = false;
};

/// Writes `text` to `path` through an AtomicFile. False if it could not be written.
[[nodiscard]] inline bool write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile f(path);
  if (!f.ok()) return false;
  f.stream() << text;
  return f.commit();
}

}  // namespace dodeca
