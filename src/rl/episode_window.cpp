#include "saferl/rl/episode_window.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace saferl {

EpisodeWindow::EpisodeWindow(int capacity, int width) : capacity_(capacity), width_(width) {
  if (capacity < 1 || width < 1) throw std::invalid_argument("EpisodeWindow: capacity and width must be >= 1");
}

void EpisodeWindow::add(const Eigen::Ref<const Eigen::MatrixXd>& episodes) {
  if (episodes.rows() != width_) throw std::invalid_argument("EpisodeWindow::add: an episode has the wrong width");
  for (Eigen::Index k = 0; k < episodes.cols(); ++k) {
    rows_.push_back(episodes.col(k));
    if (static_cast<int>(rows_.size()) > capacity_) rows_.pop_front();
  }
}

Eigen::VectorXd EpisodeWindow::mean() const {
  if (rows_.empty()) return Eigen::VectorXd::Constant(width_, std::nan(""));
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(width_);
  for (const Eigen::VectorXd& r : rows_) sum += r;
  return sum / static_cast<double>(rows_.size());
}

Eigen::VectorXd EpisodeWindow::standard_error() const {
  const auto n = static_cast<double>(rows_.size());
  if (rows_.size() < 2) return Eigen::VectorXd::Zero(width_);
  const Eigen::VectorXd m = mean();
  Eigen::VectorXd squares = Eigen::VectorXd::Zero(width_);
  for (const Eigen::VectorXd& r : rows_) squares += (r - m).cwiseAbs2();
  return (squares / (n - 1.0) / n).cwiseSqrt();
}

Eigen::VectorXd EpisodeWindow::state() const {
  Eigen::VectorXd out(static_cast<Eigen::Index>(rows_.size()) * width_);
  for (std::size_t k = 0; k < rows_.size(); ++k) out.segment(static_cast<Eigen::Index>(k) * width_, width_) = rows_[k];
  return out;
}

void EpisodeWindow::set_state(const Eigen::VectorXd& state) {
  if (state.size() % width_ != 0 || state.size() / width_ > capacity_)
    throw std::invalid_argument("episode window: " + std::to_string(state.size()) + " values are not whole episodes of " +
                                std::to_string(width_) + " values, at most " + std::to_string(capacity_));
  if (!state.allFinite()) throw std::invalid_argument("episode window: values that are not finite");
  rows_.clear();
  for (Eigen::Index k = 0; k < state.size() / width_; ++k) rows_.push_back(state.segment(k * width_, width_));
}

}  // namespace saferl
