#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "saferl/io/external.hpp"
#include "saferl/io/files.hpp"
#include "saferl/render.hpp"

namespace saferl {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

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
  const std::string ffmpeg = find_program("ffmpeg");
  if (ffmpeg.empty())
    throw std::runtime_error("video " + path_ + ": ffmpeg is not on PATH (Debian: apt-get install ffmpeg)");
  temporary_ = path_ + ".partial-" + std::to_string(::getpid()) + (mp4 ? ".mp4" : ".gif");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  // its arguments, never a shell's command line: the file names are only file names
  std::vector<std::string> argv = {ffmpeg, "-loglevel", "error", "-nostdin", "-y", "-f", "rawvideo", "-pixel_format",
                                   "rgb24", "-video_size", std::to_string(width) + "x" + std::to_string(height),
                                   "-framerate", rate, "-i", "-"};
  if (mp4)
    argv.insert(argv.end(), {"-an", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"});
  else
    argv.insert(argv.end(), {"-filter_complex", "split[a][b];[a]palettegen[p];[b][p]paletteuse", "-f", "gif"});
  argv.push_back(temporary_);
  pipe_ = std::make_unique<ProgramPipe>(argv);
}

VideoWriter::~VideoWriter() {
  pipe_.reset();
  if (!temporary_.empty()) std::remove(temporary_.c_str());
}

void VideoWriter::write(const std::vector<std::uint8_t>& rgb) {
  if (!pipe_) throw std::logic_error("video: write after close");
  const std::size_t size = static_cast<std::size_t>(width_) * height_ * 3;
  if (rgb.size() != size) throw std::invalid_argument("video: a frame of the wrong size");
  if (!pipe_->write(rgb.data(), size))
    throw std::runtime_error("video " + path_ + ": ffmpeg stopped taking frames (see its message above)");
  ++frames_;
}

long VideoWriter::close() {
  if (!pipe_) throw std::logic_error("video: closed twice");
  const int status = pipe_->close();
  pipe_.reset();
  if (status != 0)
    throw std::runtime_error("video " + path_ + ": ffmpeg failed (status " + std::to_string(status) + ")");
  // ffmpeg may exit 0 after a failed write (a full disk): the file must be whole to replace path_
  check_complete_file(temporary_, "ffmpeg");
  const std::string finished = std::move(temporary_);
  temporary_.clear();
  publish_file(finished, path_);
  return frames_;
}

}  // namespace saferl
