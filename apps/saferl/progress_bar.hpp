#pragma once
// The live progress of a training run on a terminal: one line redrawn after each iteration.
#include <chrono>
#include <string>

namespace saferl::cli {

// true when standard output is a terminal that can redraw a line (not TERM=dumb, not an MPI rank)
bool stdout_is_terminal();

class ProgressBar {
 public:
  // a run's progress.csv, its target iteration count and cost limits' sum; started now
  ProgressBar(std::string progress_csv, int start_iteration, int target_iterations, double cost_limit);
  // redraws the line from progress.csv's last row
  void update();
  // ends the line
  void finish();

 private:
  std::string path_;
  int start_, target_;
  double limit_;
  std::chrono::steady_clock::time_point started_;
  bool drawn_ = false;
};

// the text of the line for these figures, at most `width` columns
std::string progress_line(int iteration, int target, double env_steps, double steps_per_second, double elapsed_s,
                          double remaining_s, double episode_return, double episode_cost, double cost_limit, int width);

}  // namespace saferl::cli
