#pragma once
// What the trainer needs from a group of cooperating processes: a rank and a size, an element-wise
// sum in place, and a broadcast of bytes. The default communicator is the single process (every
// operation is the identity); an MPI one comes from <saferl/mpi.hpp> when saferl is built with MPI.
//
// Data-parallel training keeps every rank's parameters identical by construction: each rank holds
// its share of the batch, every quantity that is a sum or a mean over samples (gradients,
// Fisher-vector products, surrogates, KL, statistics) is summed over ranks, and everything
// computed from those sums is computed identically everywhere.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>

namespace saferl {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  // ranks on this machine (they share its cores)
  virtual int local_size() const { return 1; }
  // values <- the element-wise sum of every rank's values (the same result on every rank)
  virtual void sum(double* values, std::size_t count) const;
  // values <- the element-wise maximum of every rank's values
  virtual void max(double* values, std::size_t count) const;
  // bytes <- root's bytes on every rank
  virtual void broadcast(std::string& bytes, int root) const;
  // ends every process of the group (after a rank failed: the others would wait forever)
  [[noreturn]] virtual void abort(int code) const;

  bool is_root() const { return rank() == 0; }
  bool distributed() const { return size() > 1; }
  void sum(Eigen::Ref<Eigen::VectorXd> values) const { sum(values.data(), static_cast<std::size_t>(values.size())); }
  double sum(double value) const {
    sum(&value, 1);
    return value;
  }
  void max(Eigen::Ref<Eigen::VectorXd> values) const { max(values.data(), static_cast<std::size_t>(values.size())); }
  // true on every rank when `value` is the same on all of them
  bool agree(std::uint64_t value) const;
};

// the communicator of a single process
const Communicator& single_process();

}  // namespace saferl
