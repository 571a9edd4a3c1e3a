#include "saferl/io/csv.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace saferl {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

CsvTable::CsvTable(const std::string& text, std::string source) : source_(std::move(source)) {
  if (text.find('\r') != std::string::npos)
    throw std::invalid_argument(source_ + " has Windows line ends (\\r\\n), not the ones saferl wrote: convert them "
                                "back (dos2unix)");
  std::stringstream in(text);
  std::string line;
  if (std::getline(in, line)) columns_ = split_csv_line(line);
  while (std::getline(in, line)) rows_.push_back(split_csv_line(line));
}

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t j = 0; j < columns_.size(); ++j)
    if (columns_[j] == name) return j;
  return npos;
}

const std::string& CsvTable::text(std::size_t row, const std::string& name) const {
  static const std::string empty;
  const std::size_t j = column(name);
  return j < rows_[row].size() ? rows_[row][j] : empty;
}

double CsvTable::number(std::size_t row, const std::string& name) const {
  const std::string& f = text(row, name);
  if (f.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(f.c_str(), &end);
  if (end == f.c_str() || *end != '\0')
    throw std::runtime_error(source_ + ": row " + std::to_string(row + 1) + ", column " + name + ": '" + f +
                             "' is not a number");
  return v;
}

}  // namespace saferl
