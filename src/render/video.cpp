#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "saferl/render.hpp"

namespace saferl {

namespace {

// ffmpeg on PATH, or empty
std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t begin = 0;
  while (begin <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const std::string candidate = (end > begin ? dirs.substr(begin, end - begin) : ".") + "/ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    begin = end + 1;
  }
  return {};
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// SIGPIPE ignored while writing to ffmpeg, so that its early exit is an error here, not our end
struct IgnorePipeSignal {
  struct sigaction previous{};
  IgnorePipeSignal() {
    struct sigaction ignore{};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &ignore, &previous);
  }
  ~IgnorePipeSignal() { sigaction(SIGPIPE, &previous, nullptr); }
};

}  // namespace

VideoWriter::VideoWriter(std::string path, int width, int height, double fps)
    : path_(std::move(path)), width_(width), height_(height) {
  const bool mp4 = ends_with(path_, ".mp4"), gif = ends_with(path_, ".gif");
  if (!mp4 && !gif) throw std::invalid_argument("video " + path_ + ": the name must end in .mp4 or .gif");
  if (mp4 && (width % 2 != 0 || height % 2 != 0))
    throw std::invalid_argument("video " + path_ + ": H.264 needs an even width and height, got " +
                                std::to_string(width) + " x " + std::to_string(height));
  if (!(fps > 0 && fps <= 1000)) throw std::invalid_argument("video: fps must be in (0, 1000]");
  if (std::filesystem::is_directory(path_)) throw std::invalid_argument("video " + path_ + " is a directory");
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty())
    throw std::runtime_error("video " + path_ + ": ffmpeg is not on PATH (Debian: apt-get install ffmpeg)");
  temporary_ = path_ + ".partial-" + std::to_string(::getpid()) + (mp4 ? ".mp4" : ".gif");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::string command = shell_quoted(ffmpeg) + " -loglevel error -nostdin -y -f rawvideo -pixel_format rgb24 -video_size " +
                        std::to_string(width) + "x" + std::to_string(height) + " -framerate " + rate + " -i -";
  command += mp4 ? " -an -c:v libx264 -pix_fmt yuv420p -movflags +faststart -f mp4 "
                 : " -filter_complex 'split[a][b];[a]palettegen[p];[b][p]paletteuse' -f gif ";
  command += shell_quoted(temporary_);
  pipe_ = ::popen(command.c_str(), "w");
  if (pipe_ == nullptr) throw std::runtime_error("video " + path_ + ": cannot start ffmpeg: " + std::strerror(errno));
}

VideoWriter::~VideoWriter() {
  if (pipe_ != nullptr) {
    IgnorePipeSignal guard;
    ::pclose(pipe_);
  }
  if (!temporary_.empty()) std::remove(temporary_.c_str());
}

void VideoWriter::write(const std::vector<std::uint8_t>& rgb) {
  if (pipe_ == nullptr) throw std::logic_error("video: write after close");
  const std::size_t size = static_cast<std::size_t>(width_) * height_ * 3;
  if (rgb.size() != size) throw std::invalid_argument("video: a frame of the wrong size");
  IgnorePipeSignal guard;
  if (std::fwrite(rgb.data(), 1, size, pipe_) != size)
    throw std::runtime_error("video " + path_ + ": ffmpeg stopped taking frames (see its message above)");
  ++frames_;
}

long VideoWriter::close() {
  if (pipe_ == nullptr) throw std::logic_error("video: closed twice");
  int status = 0;
  {
    IgnorePipeSignal guard;
    status = ::pclose(pipe_);
  }
  pipe_ = nullptr;
  if (status != 0)
    throw std::runtime_error("video " + path_ + ": ffmpeg failed (status " + std::to_string(status) + ")");
  std::error_code error;
  std::filesystem::rename(temporary_, path_, error);
  if (error) throw std::runtime_error("video " + path_ + ": cannot rename the finished file: " + error.message());
  temporary_.clear();
  return frames_;
}

}  // namespace saferl
