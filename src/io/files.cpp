#include "saferl/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <stdexcept>

namespace saferl {
namespace fs = std::filesystem;

namespace {

std::mutex fault_mutex;
std::function<int(const std::string&, const char*)> fault;

// the injected errno for this operation, or 0
int injected(const std::string& path, const char* operation) {
  const std::lock_guard<std::mutex> lock(fault_mutex);
  return fault ? fault(path, operation) : 0;
}

[[noreturn]] void fail(const std::string& what, const std::string& path, int error) {
  throw std::runtime_error(what + " " + path + ": " + std::strerror(error));
}

// writes every byte, then fsync; returns 0 or the errno of the first failure
int write_all(int fd, std::string_view bytes, const std::string& path, const char* operation) {
  if (const int e = injected(path, operation)) return e;
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    written += static_cast<std::size_t>(n);
  }
  if (const int e = injected(path, "fsync")) return e;
  if (::fsync(fd) != 0) return errno;
  return 0;
}

void sync_directory(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  const int fd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;  // the rename itself has happened; durability of the entry is best effort
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::runtime_error("cannot read " + path + ": it is a directory");
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) fail("cannot read", path, errno);
  std::string out;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      ::close(fd);
      fail("cannot read", path, e);
    }
    if (n == 0) break;
    out.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string temporary = path + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot write", temporary, errno);
  int error = write_all(fd, bytes, path, "write");
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) {
    ::unlink(temporary.c_str());
    fail("cannot write", path, error);
  }
  publish_file(temporary, path);
}

void publish_file(const std::string& finished, const std::string& path) {
  int error = injected(path, "rename");
  if (error == 0 && std::rename(finished.c_str(), path.c_str()) != 0) error = errno;
  if (error != 0) {
    ::unlink(finished.c_str());
    fail("cannot write", path, error);
  }
  sync_directory(path);
}

FileWriter::FileWriter(std::string path) : path_(std::move(path)), partial_(path_ + ".partial-" + std::to_string(::getpid())) {
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail("cannot write", partial_, errno);
}

FileWriter::~FileWriter() {
  if (fd_ >= 0) {
    ::close(fd_);
    ::unlink(partial_.c_str());
  }
}

void FileWriter::write(std::string_view bytes) {
  buffer_.append(bytes);
  if (buffer_.size() >= (1u << 20)) flush();
}

void FileWriter::flush() {
  if (const int e = injected(path_, "write")) fail("cannot write", path_, e);
  std::size_t written = 0;
  while (written < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + written, buffer_.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail("cannot write", path_, n < 0 ? errno : EIO);
    written += static_cast<std::size_t>(n);
  }
  buffer_.clear();
}

void FileWriter::commit() {
  flush();
  int error = injected(path_, "fsync");
  if (error == 0 && ::fsync(fd_) != 0) error = errno;
  if (::close(fd_) != 0 && error == 0) error = errno;
  fd_ = -1;
  if (error != 0) {
    ::unlink(partial_.c_str());
    fail("cannot write", path_, error);
  }
  publish_file(partial_, path_);
}

void append_to_file(const std::string& path, std::string_view bytes) {
  // a run's files are its own: a symbolic link put in their place is not followed
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0 && errno == ELOOP)
    throw std::runtime_error("cannot append to " + path + ": it is a symbolic link, not the run's own file");
  if (fd < 0) fail("cannot append to", path, errno);
  struct stat before {};
  if (::fstat(fd, &before) != 0) {
    const int e = errno;
    ::close(fd);
    fail("cannot append to", path, e);
  }
  int error = write_all(fd, bytes, path, "append");
  if (error != 0 && ::ftruncate(fd, before.st_size) != 0) {
    // the cut failed too: say so, the file has a partial row at its end
    const int e = errno;
    ::close(fd);
    throw std::runtime_error("cannot append to " + path + ": " + std::strerror(error) +
                             ", and cutting the partial row failed: " + std::strerror(e));
  }
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error != 0) fail("cannot append to", path, error);
}

namespace testing {
void set_file_fault(std::function<int(const std::string&, const char*)> f) {
  const std::lock_guard<std::mutex> lock(fault_mutex);
  fault = std::move(f);
}
}  // namespace testing

}  // namespace saferl
