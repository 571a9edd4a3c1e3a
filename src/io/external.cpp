#include "saferl/io/external.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

extern char** environ;

namespace saferl {
namespace fs = std::filesystem;

namespace {

// SIGPIPE ignored while it lives, so that a reader's early exit is an error here, not our end
struct IgnorePipeSignal {
  struct sigaction previous{};
  IgnorePipeSignal() {
    struct sigaction ignore{};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &previous);
  }
  ~IgnorePipeSignal() { sigaction(SIGPIPE, &previous, nullptr); }
};

std::vector<char*> c_arguments(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("run_program: no program named");
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

[[noreturn]] void cannot_start(const std::string& program, int error) {
  throw std::runtime_error("cannot start " + program + ": " + std::strerror(error) +
                           (error == ENOENT ? " (is it installed and on PATH?)" : ""));
}

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool ends_with_bytes(const std::string& data, const std::string& tail) {
  return data.size() >= tail.size() && data.compare(data.size() - tail.size(), tail.size(), tail) == 0;
}

std::uint64_t big_endian(const std::string& data, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | static_cast<unsigned char>(data[at + static_cast<std::size_t>(i)]);
  return v;
}

// an MP4 file: top-level boxes (32-bit size, or 1 and a 64-bit size) chained to the file's end
bool complete_mp4(const std::string& data) {
  std::size_t at = 0;
  bool moov = false, mdat = false;
  while (at < data.size()) {
    if (data.size() - at < 8) return false;
    std::uint64_t size = big_endian(data, at, 4);
    const std::string type = data.substr(at + 4, 4);
    std::size_t header = 8;
    if (size == 1) {
      if (data.size() - at < 16) return false;
      size = big_endian(data, at + 8, 8);
      header = 16;
    } else if (size == 0) {
      size = data.size() - at;  // "to the end of the file"
    }
    if (size < header || size > data.size() - at) return false;
    moov = moov || type == "moov";
    mdat = mdat || type == "mdat";
    at += static_cast<std::size_t>(size);
  }
  return moov && mdat;
}

}  // namespace

std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return ::access(name.c_str(), X_OK) == 0 ? name : std::string();
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string candidate = (end > begin ? dirs.substr(begin, end - begin) : ".") + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0 && !fs::is_directory(candidate)) return candidate;
    begin = end + 1;
  }
  return {};
}

int run_program(const std::vector<std::string>& argv, const std::string& output_path) {
  std::vector<char*> args = c_arguments(argv);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  if (!output_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, output_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) cannot_start(argv[0], rc);
  return wait_for(pid);
}

ProgramPipe::ProgramPipe(const std::vector<std::string>& argv) {
  std::vector<char*> args = c_arguments(argv);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) cannot_start(argv[0], errno);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);  // dup2 clears close-on-exec on stdin
  const int rc = posix_spawnp(&pid_, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    pid_ = -1;
    cannot_start(argv[0], rc);
  }
  fd_ = fds[1];
}

ProgramPipe::~ProgramPipe() {
  if (pid_ > 0) close();
}

bool ProgramPipe::write(const void* data, std::size_t size) {
  if (fd_ < 0) throw std::logic_error("ProgramPipe: write after close");
  const IgnorePipeSignal guard;
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd_, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

int ProgramPipe::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  const int status = pid_ > 0 ? wait_for(pid_) : -1;
  pid_ = -1;
  return status;
}

std::string gnuplot_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || (c != 0 && std::strchr(" .,_-+/:=()%", c) != nullptr)) {
      out += ch;
    } else {
      char escape[5];
      std::snprintf(escape, sizeof escape, "\\%03o", c);
      out += escape;
    }
  }
  return out + "\"";
}

void check_complete_file(const std::string& path, const std::string& writer) {
  const std::string extension = lower_extension(path);
  if (extension != ".png" && extension != ".svg" && extension != ".gif" && extension != ".mp4")
    throw std::invalid_argument("check_complete_file: no check for the format of " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(writer + " wrote no file " + path);
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (data.empty()) throw std::runtime_error(writer + " left " + path + " empty (is the disk full?)");
  bool complete = false;
  if (extension == ".png") {
    complete = data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0 && ends_with_bytes(data, std::string("IEND\xae\x42\x60\x82", 8));
  } else if (extension == ".svg") {
    std::string trimmed = data;
    while (!trimmed.empty() && std::isspace(static_cast<unsigned char>(trimmed.back()))) trimmed.pop_back();
    complete = trimmed.find("<svg") != std::string::npos && ends_with_bytes(trimmed, "</svg>");
  } else if (extension == ".gif") {
    complete = data.size() > 13 && (data.compare(0, 6, "GIF89a") == 0 || data.compare(0, 6, "GIF87a") == 0) &&
               data.back() == '\x3b';
  } else {
    complete = complete_mp4(data);
  }
  if (!complete)
    throw std::runtime_error(writer + " left an incomplete " + extension.substr(1) + " file in " + path + " (" +
                             std::to_string(data.size()) + " bytes; is the disk full?)");
}

}  // namespace saferl
