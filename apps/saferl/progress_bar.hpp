#pragma once
// The live progress of a training run on a terminal: one line redrawn after each iteration.
#include <chrono>
#include <string>
#include <vector>

namespace saferl::cli {

// true when standard output is a terminal that can redraw a line (not TERM=dumb, not an MPI rank)
bool stdout_is_terminal();

class ProgressBar {
 public:
  // a run directory, its target iteration count and cost limits' sum; started now
  ProgressBar(std::string run_dir, int start_iteration, int target_iterations, double cost_limit);
  // redraws the line from progress.csv's last row
  void update();
  // ends the line
  void finish();

 private:
  std::string run_dir_;
  int start_, target_;
  double limit_;
  std::chrono::steady_clock::time_point started_;
  bool drawn_ = false;
};

// the text of the line for these figures, at most `width` columns
std::string progress_line(int iteration, int target, double env_steps, double steps_per_second, double elapsed_s,
                          double remaining_s, double episode_return, double episode_cost, double cost_limit, int width);

// ---- a sweep's progress: a line per running run and the sweep's remaining time ----

// one run of a sweep as its status shows it
struct SweepRun {
  enum class State { queued, running, finished, failed };
  std::string label;
  State state = State::queued;
  int start = 0;           // iterations done when the sweep started it (a resumed run's)
  int done = 0;            // iterations done now
  int target = 0;          // iterations it trains to
  double elapsed_s = 0.0;  // since the sweep started it
};

// the seconds until the sweep ends with `parallel` runs at once: each running run at its own pace
// since it started (seconds per iteration), each queued run at the mean pace of those measured,
// started in the first slot that frees up, in order. NaN while no run has a pace yet.
double sweep_remaining_seconds(const std::vector<SweepRun>& runs, int parallel);

// the status block: a line per running run (iterations, pace, time left), then one of totals
std::vector<std::string> sweep_status(const std::vector<SweepRun>& runs, int parallel, int width);

// the terminal's width in columns (100 when it cannot be read)
int terminal_columns();

// iterations in a run directory's progress.csv (its rows; 0 when it has none yet)
int progress_rows(const std::string& run_dir);

}  // namespace saferl::cli
