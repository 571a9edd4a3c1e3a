#pragma once
// Tables in CSV as saferl writes them (progress.csv, a rollout's rows): a header line of column
// names, then one line of comma-separated fields per row. No quoting: saferl's fields are numbers,
// hexadecimal hashes and names without commas.

#include <cstddef>
#include <string>
#include <vector>

namespace saferl {

// a line's fields: "a,,b," is {"a", "", "b", ""}; an empty line has none
std::vector<std::string> split_csv_line(const std::string& line);

class CsvTable {
 public:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

  // the table in `text`; `source` names it in errors. Throws std::invalid_argument when the text
  // has Windows line ends (\r\n), which saferl never writes. Every line after the header is a
  // row, an empty one included (with no fields).
  CsvTable(const std::string& text, std::string source);

  const std::string& source() const { return source_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_.size(); }
  const std::vector<std::string>& fields(std::size_t row) const { return rows_[row]; }
  // the column's position, or npos
  std::size_t column(const std::string& name) const;
  bool has(const std::string& name) const { return column(name) != npos; }
  // row's field in column `name`: empty when the column or the field is absent
  const std::string& text(std::size_t row, const std::string& name) const;
  // the same as a number: NaN when empty or absent; throws std::runtime_error naming the source,
  // the row (from 1) and the column when it is not a number
  double number(std::size_t row, const std::string& name) const;

 private:
  std::string source_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace saferl
