#pragma once
// Reading progress.csv back: one row per iteration as the trainer appends them (Trainer's column
// table writes the header and the rows), for every reader: resume, plot, report, the sweep's
// progress bars and Python's results.

#include <optional>
#include <string>

#include "saferl/io/csv.hpp"

namespace saferl {

// RUN_DIR/progress.csv as a table; throws std::runtime_error when it cannot be read, and
// std::invalid_argument for Windows line ends
CsvTable read_progress(const std::string& run_dir);

// what is wrong with row `row` (from 0) as the trainer writes rows: "" when it is whole (as many
// fields as columns, each empty, a number, or for policy_hash hexadecimal), else what is wrong,
// e.g. "has 3 fields for its header's 31 (cut short)" or "has 'abc' in its kl column"
std::string progress_row_defect(const CsvTable& progress, std::size_t row);

// the rows that hold an iteration (not empty: a reader polling a file being written may see the
// end of a line still to come as an empty one)
std::size_t progress_rows(const CsvTable& progress);

// the index of the last row that holds an iteration (the latest one written), or none
std::optional<std::size_t> last_progress_row(const CsvTable& progress);

}  // namespace saferl
