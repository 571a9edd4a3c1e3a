#pragma once
// MPI for saferl (the target saferl::mpi, built when CMake finds MPI).
//
//   int main(int argc, char** argv) {
//     saferl::MpiSession mpi(argc, argv);          // MPI_Init when started by mpirun, else nothing
//     saferl::Trainer trainer(config, dir, mpi.world());
//
// A session started outside mpirun (no launcher variables in the environment) does not touch MPI
// at all, so a single process runs exactly as it does without MPI.

#include <memory>

#include "saferl/core/communicator.hpp"

namespace saferl {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  // MPI_COMM_WORLD, or the single process when not started by an MPI launcher
  const Communicator& world() const;
  bool active() const { return initialized_; }

 private:
  bool initialized_ = false;
  std::unique_ptr<Communicator> world_;
};

// whether this process was started by an MPI launcher (mpirun, mpiexec, srun with PMI/PMIx)
bool launched_by_mpi();

}  // namespace saferl
