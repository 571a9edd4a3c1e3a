// The live progress of a training run (progress_bar.hpp).
#include "progress_bar.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include <saferl/run/progress.hpp>

namespace saferl::cli {
namespace {

std::string duration(double seconds) {
  if (!(seconds >= 0) || !std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char text[32];
  if (s >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

std::string quantity(double v) {
  char text[32];
  if (v >= 1e6)
    std::snprintf(text, sizeof text, "%.2fM", v / 1e6);
  else if (v >= 1e4)
    std::snprintf(text, sizeof text, "%.1fk", v / 1e3);
  else
    std::snprintf(text, sizeof text, "%.0f", v);
  return text;
}

int terminal_width() {
  winsize w{};
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 100;
}

}  // namespace

bool stdout_is_terminal() {
  const char* term = std::getenv("TERM");
  // an MPI launcher gives its ranks pseudo-terminals whatever its own output is
  const bool mpi = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
  return !mpi && ::isatty(STDOUT_FILENO) == 1 && !(term != nullptr && std::strcmp(term, "dumb") == 0);
}

std::string progress_line(int iteration, int target, double env_steps, double steps_per_second, double elapsed_s,
                          double remaining_s, double episode_return, double episode_cost, double cost_limit, int width) {
  const double share = target > 0 ? static_cast<double>(iteration) / target : 1.0;
  constexpr int kBar = 12;
  const int filled = static_cast<int>(std::floor(share * kBar));
  std::string bar = "[";
  for (int i = 0; i < kBar; ++i) bar += i < filled ? '=' : (i == filled ? '>' : ' ');
  bar += "]";
  char text[256];
  // the figures that matter most first, so that a narrow terminal cuts the least useful
  std::snprintf(text, sizeof text, "%s %3.0f%% %s steps %s/s %s elapsed, %s left  return %.5g  cost %.4g/%g  it %d/%d",
                bar.c_str(), 100.0 * share, quantity(env_steps).c_str(), quantity(steps_per_second).c_str(),
                duration(elapsed_s).c_str(), duration(remaining_s).c_str(), episode_return, episode_cost, cost_limit,
                iteration, target);
  std::string line = text;
  if (width > 1 && static_cast<int>(line.size()) > width - 1) line.resize(static_cast<std::size_t>(width - 1));
  return line;
}

ProgressBar::ProgressBar(std::string run_dir, int start_iteration, int target_iterations, double cost_limit)
    : run_dir_(std::move(run_dir)),
      start_(start_iteration),
      target_(target_iterations),
      limit_(cost_limit),
      started_(std::chrono::steady_clock::now()) {}

void ProgressBar::update() {
  std::string text;
  try {
    const CsvTable progress = read_progress(run_dir_);
    const std::optional<std::size_t> last = last_progress_row(progress);
    if (!last) return;
    const std::size_t row = *last;
    const int iteration = static_cast<int>(progress.number(row, "iteration"));
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    const int done = iteration - start_;
    const double remaining = done > 0 ? elapsed / done * (target_ - iteration) : NAN;
    text = progress_line(iteration, target_, progress.number(row, "env_steps"), progress.number(row, "steps_per_second"),
                         elapsed, remaining, progress.number(row, "episode_return"),
                         progress.number(row, "episode_cost"), limit_, terminal_width());
  } catch (const std::exception&) {
    return;  // a file this cannot read is the trainer's to name; the line stays as it was
  }
  std::printf("\r%s\x1b[K", text.c_str());
  std::fflush(stdout);
  drawn_ = true;
}

void ProgressBar::finish() {
  if (drawn_) std::printf("\n");
  std::fflush(stdout);
}

namespace {

// a running run's seconds per iteration since the sweep started it (NaN before its first)
double pace(const SweepRun& r) {
  const int done = r.done - r.start;
  return done > 0 ? r.elapsed_s / done : NAN;
}

double mean_pace(const std::vector<SweepRun>& runs) {
  double sum = 0.0;
  int n = 0;
  for (const SweepRun& r : runs)
    if (r.state == SweepRun::State::running && std::isfinite(pace(r))) {
      sum += pace(r);
      ++n;
    }
  return n > 0 ? sum / n : NAN;
}

}  // namespace

double sweep_remaining_seconds(const std::vector<SweepRun>& runs, int parallel) {
  const double mean = mean_pace(runs);
  if (!std::isfinite(mean)) return NAN;
  // each slot's time until it is free: a running run's remainder, or nothing
  std::vector<double> slots;
  for (const SweepRun& r : runs)
    if (r.state == SweepRun::State::running) {
      const double p = std::isfinite(pace(r)) ? pace(r) : mean;
      slots.push_back(p * std::max(0, r.target - r.done));
    }
  while (static_cast<int>(slots.size()) < std::max(1, parallel)) slots.push_back(0.0);
  for (const SweepRun& r : runs)
    if (r.state == SweepRun::State::queued) {
      auto first_free = std::min_element(slots.begin(), slots.end());
      *first_free += mean * std::max(0, r.target - r.done);
    }
  return *std::max_element(slots.begin(), slots.end());
}

std::vector<std::string> sweep_status(const std::vector<SweepRun>& runs, int parallel, int width) {
  std::vector<std::string> lines;
  int counts[4] = {0, 0, 0, 0};
  for (const SweepRun& r : runs) {
    ++counts[static_cast<int>(r.state)];
    if (r.state != SweepRun::State::running) continue;
    const double p = pace(r);
    char per[32] = "? s";
    if (std::isfinite(p)) std::snprintf(per, sizeof per, "%.1f s", p);
    char text[256];
    std::snprintf(text, sizeof text, "  %-28s %5d/%d it  %s/it  %s left", r.label.c_str(), r.done, r.target, per,
                  duration(std::isfinite(p) ? p * std::max(0, r.target - r.done) : NAN).c_str());
    lines.emplace_back(text);
  }
  char total[256];
  std::snprintf(total, sizeof total, "  %d running, %d queued, %d finished, %d failed; the sweep: %s left (estimate)",
                counts[1], counts[0], counts[2], counts[3], duration(sweep_remaining_seconds(runs, parallel)).c_str());
  lines.emplace_back(total);
  for (std::string& line : lines)
    if (width > 1 && static_cast<int>(line.size()) > width - 1) line.resize(static_cast<std::size_t>(width - 1));
  return lines;
}

int progress_rows(const std::string& run_dir) {
  try {
    return static_cast<int>(saferl::progress_rows(read_progress(run_dir)));
  } catch (const std::exception&) {
    return 0;  // not written yet (or not readable): no rows to show
  }
}

int terminal_columns() { return terminal_width(); }

}  // namespace saferl::cli
