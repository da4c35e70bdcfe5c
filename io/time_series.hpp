#pragma once
// HDF5 time series (DESIGN section 9): one extendible 1-D dataset per column, each with a "unit"
// attribute, appended row by row during the run. The file is written in SWMR mode (HDF5 1.10
// single-writer/multiple-reader) and flushed after every append, so it can be read while the run
// goes on and stays readable after a crash. Plain header: no HDF5 types leak out.
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace io {

class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class TimeSeriesWriter {
 public:
  struct Column {
    std::string name, unit, description;
  };
  // Creates (truncates) `path`; columns are fixed at creation. Throws IoError naming the path.
  TimeSeriesWriter(const std::string& path, std::vector<Column> columns,
                   const std::vector<std::pair<std::string, std::string>>& attributes = {});
  ~TimeSeriesWriter();
  TimeSeriesWriter(const TimeSeriesWriter&) = delete;
  TimeSeriesWriter& operator=(const TimeSeriesWriter&) = delete;

  // Appends one row (values in column order) and flushes it to disk.
  void append(const std::vector<double>& row);
  std::size_t rows() const { return rows_; }
  const std::string& path() const { return path_; }
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::size_t columns_ = 0, rows_ = 0;
};

// Reads one column of a time-series (or any 1-D double dataset) file.
std::vector<double> read_column(const std::string& path, const std::string& name);
std::string read_unit(const std::string& path, const std::string& name);

// Writes named 1-D double arrays (with units) to a new HDF5 file, atomically: a temporary file is
// written, flushed and renamed, so `path` is either complete or absent.
struct NamedArray {
  std::string name, unit;
  std::vector<double> values;
};
void write_arrays_atomically(const std::string& path, const std::vector<NamedArray>& arrays,
                             const std::vector<std::pair<std::string, std::string>>& attributes = {});

}  // namespace io
