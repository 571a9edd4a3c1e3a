#include "saferl/run/progress.hpp"

#include <cstdlib>
#include <filesystem>

#include "saferl/io/files.hpp"
#include "saferl/run/run_directory.hpp"

namespace saferl {

CsvTable read_progress(const std::string& run_dir) {
  const std::string path = (std::filesystem::path(run_dir) / kProgressFile).string();
  return CsvTable(read_file(path), path);
}

std::string progress_row_defect(const CsvTable& progress, std::size_t row) {
  const std::vector<std::string>& fields = progress.fields(row);
  const std::size_t columns = progress.columns().size();
  if (fields.size() != columns)
    return "has " + std::to_string(fields.size()) + " fields for its header's " + std::to_string(columns) +
           (fields.size() < columns ? " (cut short)" : "");
  for (std::size_t j = 0; j < fields.size(); ++j) {
    const std::string& f = fields[j];
    if (f.empty()) continue;
    bool ok = true;
    if (progress.columns()[j] == "policy_hash") {
      ok = f.find_first_not_of("0123456789abcdef") == std::string::npos;
    } else {
      char* end = nullptr;
      std::strtod(f.c_str(), &end);
      ok = end == f.c_str() + f.size();
    }
    if (!ok) return "has '" + f + "' in its " + progress.columns()[j] + " column";
  }
  return "";
}

std::size_t progress_rows(const CsvTable& progress) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < progress.rows(); ++i)
    if (!progress.fields(i).empty()) ++n;
  return n;
}

std::optional<std::size_t> last_progress_row(const CsvTable& progress) {
  for (std::size_t i = progress.rows(); i > 0; --i)
    if (!progress.fields(i - 1).empty()) return i - 1;
  return std::nullopt;
}

}  // namespace saferl
