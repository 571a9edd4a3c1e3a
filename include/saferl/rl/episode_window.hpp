#pragma once
// The last N completed episodes' statistics, across iterations: what J_C is measured on when it is
// not the batch's own episodes (cost_window: the most-used peer estimates J_C as the mean cost of
// its logger's last 50 episodes). Each episode is a row of values (its return, its true costs,
// the costs the update constrains); rows enter in the order the episodes completed (batch after
// batch, within a batch in copy order) and the oldest leave first.

#include <Eigen/Core>
#include <deque>

namespace saferl {

class EpisodeWindow {
 public:
  // `capacity` episodes of `width` values each (capacity >= 1, width >= 1)
  EpisodeWindow(int capacity, int width);
  // appends episodes, one per column (width x k), dropping the oldest beyond capacity
  void add(const Eigen::Ref<const Eigen::MatrixXd>& episodes);
  int size() const { return static_cast<int>(rows_.size()); }
  int capacity() const { return capacity_; }
  // the mean of each value over the episodes held (width; NaN when empty)
  Eigen::VectorXd mean() const;
  // the standard error of each mean (sample standard deviation / sqrt(n); 0 with fewer than 2)
  Eigen::VectorXd standard_error() const;
  // the rows, oldest first, flattened (size() * width values), for a checkpoint; and back (a
  // whole number of rows, at most capacity, else std::invalid_argument)
  Eigen::VectorXd state() const;
  void set_state(const Eigen::VectorXd& state);

 private:
  int capacity_, width_;
  std::deque<Eigen::VectorXd> rows_;
};

}  // namespace saferl
