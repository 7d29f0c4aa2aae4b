#include "trussplan/io/atomic_write.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "trussplan/io/errors.hpp"

namespace trussplan::io {
namespace {

std::string errno_text(int error) {
  return std::strerror(error);
}

std::filesystem::path directory_of(const std::filesystem::path& file) {
  return file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
}

/// Closes the descriptor and removes the temporary file unless released after the rename.
class TemporaryFile {
 public:
  TemporaryFile(std::filesystem::path path, int fd) : path_(std::move(path)), fd_(fd) {}
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;
  ~TemporaryFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }

  int fd() const { return fd_; }
  const std::filesystem::path& path() const { return path_; }
  /// Closes the descriptor; returns 0 or the errno of a failed close (which can report a failed
  /// delayed write).
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }
  void mark_renamed() { renamed_ = true; }

 private:
  std::filesystem::path path_;
  int fd_;
  bool renamed_ = false;
};

/// Creates a new file beside `file` with a name no other writer uses. Opening with O_EXCL and
/// mode 0666 lets the umask decide the final permissions, as for any newly created file.
TemporaryFile create_temporary_beside(const std::filesystem::path& file) {
  static std::atomic<unsigned> counter{0};
  const std::filesystem::path directory = directory_of(file);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::filesystem::path candidate =
        directory / ("." + file.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                     std::to_string(counter.fetch_add(1)));
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return TemporaryFile(candidate, fd);
    if (errno != EEXIST) {
      throw OutputError(
          file, errno_text(errno) + " (creating a temporary file in " + directory.string() + ")");
    }
  }
  throw OutputError(file, "could not find a free temporary file name in " + directory.string());
}

}  // namespace

void write_file_atomically(const std::filesystem::path& file, std::string_view contents) {
  if (file.empty() || !file.has_filename()) throw OutputError(file, "not a file name");
  TemporaryFile temporary = create_temporary_beside(file);
  std::size_t written = 0;
  while (written < contents.size()) {
    const ssize_t n = ::write(temporary.fd(), contents.data() + written, contents.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(file, errno_text(errno));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(temporary.fd()) != 0) throw OutputError(file, errno_text(errno));
  if (const int error = temporary.close(); error != 0) throw OutputError(file, errno_text(error));
  if (std::rename(temporary.path().c_str(), file.c_str()) != 0) {
    throw OutputError(file, errno_text(errno));
  }
  temporary.mark_renamed();
  // Make the rename itself durable; a failure here leaves a complete file, so it is not an error.
  if (const int dir_fd = ::open(directory_of(file).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace trussplan::io
