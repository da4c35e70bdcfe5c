#pragma once
// The sweep's CSV outputs read back in tests (apps/slope_impact/ensemble.hpp): header names and rows
// of cells, quoted labels kept whole; empty cells are NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace sweepcsv {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;
  double at(std::size_t row, const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return rows[row][k].empty() ? std::nan("") : std::stod(rows[row][k]);
    ADD_FAILURE() << "no column " << name;
    return std::nan("");
  }
  // The row whose first cell is `key` (e.g. the case number), or -1.
  long find(const std::string& key) const {
    for (std::size_t r = 0; r < rows.size(); ++r)
      if (!rows[r].empty() && rows[r][0] == key) return long(r);
    return -1;
  }
};

inline Csv read_csv(const std::filesystem::path& p) {
  Csv c;
  std::stringstream in(slurp(p));
  auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (char ch : line) {
      if (ch == '"') quoted = !quoted;
      else if (ch == ',' && !quoted) { out.push_back(cur); cur.clear(); }
      else cur.push_back(ch);
    }
    out.push_back(cur);
    return out;
  };
  std::string line;
  if (std::getline(in, line)) c.names = cells(line);
  while (std::getline(in, line))
    if (!line.empty()) c.rows.push_back(cells(line));
  return c;
}

}  // namespace sweepcsv
