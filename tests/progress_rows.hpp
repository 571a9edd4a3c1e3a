#pragma once
// A run's progress.csv as the tests read it: each row's fields by column name.

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace saferl::testing {

struct Row {
  std::map<std::string, std::string> fields;
  double number(const std::string& key) const { return std::stod(fields.at(key)); }
};

inline std::vector<Row> read_progress(const std::string& dir) {
  std::ifstream in(std::filesystem::path(dir) / "progress.csv");
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string f; std::getline(hs, f, ',');) header.push_back(f);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    Row r;
    std::stringstream ls(line);
    std::size_t i = 0;
    for (std::string f; std::getline(ls, f, ','); ++i) r.fields[header.at(i)] = f;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace saferl::testing
