// libFuzzer target: a run directory's own files as resume and eval read them. A run of two
// iterations is trained once (PointCircle, 200 steps an iteration); each input replaces one of
// its files in a copy, chosen by the first byte: config.yaml (read as eval reads it), progress.csv
// or the TensorBoard events file (through Trainer::resume, which checks the rows against the
// checkpoint and cuts or rebuilds the events). Accepted means round-trips: the config written
// back reads to itself; a resumed run holds its rows 1 and 2 under the header, and resuming it
// again leaves progress.csv and the events as they were. Anything but a clear
// std::invalid_argument or std::runtime_error is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <saferl/config/config.hpp>
#include <saferl/io/files.hpp>
#include <saferl/run/tensorboard.hpp>
#include <saferl/train/trainer.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path& trained_run() {
  static const fs::path run = [] {
    std::string scratch = (fs::temp_directory_path() / "saferl-fuzz-run-files-XXXXXX").string();
    if (::mkdtemp(scratch.data()) == nullptr) std::abort();
    const fs::path dir = fs::path(scratch) / "run";
    saferl::ConfigSources sources;
    sources.flags = {{"--env", "env", "PointCircle"}, {"--iterations", "iterations", "2"},
                     {"--batch-size", "batch_size", "200"}, {"--threads", "threads", "1"}};
    saferl::Trainer trainer(saferl::resolve_config(sources), dir.string());
    if (!trainer.run(nullptr)) std::abort();
    return dir;
  }();
  return run;
}

std::string read(const fs::path& p) { return fs::exists(p) ? saferl::read_file(p.string()) : std::string("(none)"); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0 || size > 65536) return 0;
  const fs::path& base = trained_run();
  const fs::path work = base.parent_path() / "work";
  fs::remove_all(work);
  fs::create_directory(work);
  for (const char* name : {"config.yaml", "progress.csv", "checkpoint.bin", saferl::kTensorBoardFile})
    fs::copy_file(base / name, work / name);
  const char* files[] = {"config.yaml", "progress.csv", saferl::kTensorBoardFile};
  const char* file = files[data[0] % 3];
  saferl::write_file_atomically((work / file).string(),
                                std::string(reinterpret_cast<const char*>(data) + 1, size - 1));
  try {
    if (data[0] % 3 == 0) {
      const saferl::TrainConfig config = saferl::read_run_config(work.string());
      saferl::write_file_atomically((work / "config.yaml").string(), saferl::to_yaml(config));
      if (saferl::to_yaml(saferl::read_run_config(work.string())) != saferl::to_yaml(config)) __builtin_trap();
      return 0;
    }
    saferl::Trainer::resume(work.string()).reset();
    const std::string progress = read(work / "progress.csv"), events = read(work / saferl::kTensorBoardFile);
    int lines = 0;
    for (const char ch : progress) lines += ch == '\n';
    if (lines != 3 || progress.find("\n1,") == std::string::npos || progress.find("\n2,") == std::string::npos)
      __builtin_trap();
    saferl::Trainer::resume(work.string()).reset();
    if (read(work / "progress.csv") != progress || read(work / saferl::kTensorBoardFile) != events) __builtin_trap();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
