// saferl: the command-line front end.

#include <CLI/CLI.hpp>
#include <sys/prctl.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <saferl/saferl.hpp>
#ifdef SAFERL_HAVE_MPI
#include <saferl/mpi.hpp>
#endif

#include "commands.hpp"
#include "plugins.hpp"

namespace {
// An iteration allocates and frees the same large buffers every time (the trust region's passes
// over the batch, tens of MB). glibc's defaults hand blocks over ~128 KiB to the kernel when freed
// and take them back as fresh pages, whose first touch (page faults, zeroing) measured 5-10% of the
// policy update on SafetyHalfCheetahVelocity-v1 (docs/PERFORMANCE.md). A training keeps its
// freed memory instead: blocks up to 32 MiB come from the heap, and the heap is not trimmed below
// 1 GiB of free space. The peak memory is unchanged; it is not given back before the process ends.
void keep_freed_memory() {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}
}  // namespace

int main(int argc, char** argv) {
  keep_freed_memory();
  // a sweep's training (experiment_commands.cpp): it stops like Ctrl-C when its sweep ends
  if (const char* parent = std::getenv("SAFERL_SWEEP_PARENT"); parent != nullptr) {
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (std::to_string(::getppid()) != parent) return 143;  // the sweep ended before this started
  }
#ifdef SAFERL_HAVE_MPI
  // MPI only when started by mpirun: a plain run never touches it
  saferl::MpiSession mpi(argc, argv);
  const saferl::Communicator& world = mpi.world();
#else
  const saferl::Communicator& world = saferl::single_process();
#endif
  CLI::App app{"saferl: constrained policy optimisation (CPO) in C++"};
  saferl::cli::Commands c;
  saferl::cli::define_commands(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    saferl::cli::refuse_empty_values(app);
    std::vector<std::string> libraries = saferl::cli::plugins_from_environment();
    libraries.insert(libraries.end(), c.plugins.begin(), c.plugins.end());
    saferl::cli::load_plugins(libraries);
    if (*c.demo_cmd) return saferl::cli::run_demo(c.demo);
    if (*c.envs_cmd) return saferl::cli::run_envs(c.xml_of);
    if (*c.algos_cmd) {
      if (c.algos_markdown) {
        std::fputs(saferl::algorithms_markdown().c_str(), stdout);
        return 0;
      }
      for (const saferl::AlgorithmEntry& a : saferl::algorithms()) {
        std::printf("%-10s %s (%s)%s\n", a.name.c_str(), a.title.c_str(), a.reference.c_str(),
                    a.constrained ? "" : "; unconstrained");
        for (const saferl::AlgorithmParameter& p : a.parameters) std::printf("%12s%s: %s\n", "", p.key.c_str(), p.help.c_str());
      }
      return 0;
    }
    if (*c.rollout_cmd) return saferl::cli::run_rollout(c.rollout);
    if (*c.render_cmd) return saferl::cli::run_render(c.render);
    if (*c.train_cmd) return saferl::cli::run_train(c.train, world);
    if (*c.bench_cmd) return saferl::cli::run_bench(c.bench, world);
    if (*c.eval_cmd) return saferl::cli::run_eval(c.eval);
    if (*c.export_cmd) return saferl::cli::run_export(c.export_run, c.export_out, c.export_namespace);
    if (*c.sweep_cmd) return saferl::cli::run_sweep(c.sweep);
    if (*c.plot_cmd) return saferl::cli::run_plot(c.plot);
    if (*c.report_cmd) return saferl::cli::run_report(c.report);
  } catch (const std::exception& e) {
    if (world.distributed()) {
      // the other ranks may be waiting for this one: stop them all
      std::fprintf(stderr, "saferl: error (rank %d of %d): %s\n", world.rank(), world.size(), e.what());
      std::fflush(stderr);
      world.abort(1);
    }
    std::fprintf(stderr, "saferl: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
