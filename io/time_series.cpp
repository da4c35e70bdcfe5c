#include "io/time_series.hpp"

#include <hdf5.h>

#include <cstdio>
#include <filesystem>

namespace io {

namespace {

void set_string_attribute(hid_t obj, const std::string& name, const std::string& value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.empty() ? 1 : value.size());
  hid_t space = H5Screate(H5S_SCALAR);
  hid_t attr = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.empty() ? "" : value.c_str());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

struct Silence {  // HDF5 prints its own error stack by default; we throw instead
  H5E_auto2_t fn;
  void* data;
  Silence() { H5Eget_auto2(H5E_DEFAULT, &fn, &data); H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
  ~Silence() { H5Eset_auto2(H5E_DEFAULT, fn, data); }
};

}  // namespace

struct TimeSeriesWriter::Impl {
  hid_t file = -1;
  std::vector<hid_t> sets;
};

TimeSeriesWriter::TimeSeriesWriter(const std::string& path, std::vector<Column> columns,
                                   const std::vector<std::pair<std::string, std::string>>& attributes)
    : impl_(std::make_unique<Impl>()), path_(path), columns_(columns.size()) {
  Silence quiet;
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);  // needed for SWMR
  impl_->file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (impl_->file < 0) throw IoError(path + ": cannot create the HDF5 time series (directory missing, unwritable or disk full)");
  for (const auto& [k, v] : attributes) set_string_attribute(impl_->file, k, v);
  for (const auto& c : columns) {
    hsize_t dims = 0, maxdims = H5S_UNLIMITED, chunk = 256;
    hid_t space = H5Screate_simple(1, &dims, &maxdims);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    hid_t ds = H5Dcreate2(impl_->file, c.name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    H5Pclose(dcpl);
    H5Sclose(space);
    if (ds < 0) throw IoError(path + ": cannot create dataset '" + c.name + "'");
    set_string_attribute(ds, "unit", c.unit);
    if (!c.description.empty()) set_string_attribute(ds, "description", c.description);
    impl_->sets.push_back(ds);
  }
  if (H5Fstart_swmr_write(impl_->file) < 0) throw IoError(path + ": cannot start SWMR writing");
}

TimeSeriesWriter::~TimeSeriesWriter() {
  try {
    close();
  } catch (...) {
  }
}

void TimeSeriesWriter::append(const std::vector<double>& row) {
  if (row.size() != columns_)
    throw IoError(path_ + ": append of " + std::to_string(row.size()) + " values to " + std::to_string(columns_) + " columns");
  if (impl_->file < 0) throw IoError(path_ + ": append after close");
  Silence quiet;
  const hsize_t n = rows_ + 1, at = rows_, one = 1;
  for (std::size_t c = 0; c < columns_; ++c) {
    hid_t ds = impl_->sets[c];
    if (H5Dset_extent(ds, &n) < 0) throw IoError(path_ + ": cannot extend dataset (disk full?)");
    hid_t fs = H5Dget_space(ds);
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, &at, nullptr, &one, nullptr);
    hid_t ms = H5Screate_simple(1, &one, nullptr);
    const herr_t st = H5Dwrite(ds, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, &row[c]);
    H5Sclose(ms);
    H5Sclose(fs);
    if (st < 0) throw IoError(path_ + ": write failed (disk full or file removed?)");
  }
  if (H5Fflush(impl_->file, H5F_SCOPE_LOCAL) < 0) throw IoError(path_ + ": flush failed (disk full?)");
  ++rows_;
}

void TimeSeriesWriter::close() {
  if (!impl_ || impl_->file < 0) return;
  Silence quiet;
  for (hid_t ds : impl_->sets) H5Dclose(ds);
  impl_->sets.clear();
  H5Fclose(impl_->file);
  impl_->file = -1;
}

std::vector<double> read_column(const std::string& path, const std::string& name) {
  Silence quiet;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw IoError(path + ": cannot open HDF5 file");
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (ds < 0) {
    H5Fclose(f);
    throw IoError(path + ": no dataset '" + name + "'");
  }
  hid_t sp = H5Dget_space(ds);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  std::vector<double> v(n);
  if (n) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(ds);
  H5Fclose(f);
  return v;
}

std::string read_unit(const std::string& path, const std::string& name) {
  Silence quiet;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw IoError(path + ": cannot open HDF5 file");
  std::string out;
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    hid_t a = H5Aopen(ds, "unit", H5P_DEFAULT);
    if (a >= 0) {
      hid_t t = H5Aget_type(a);
      out.resize(H5Tget_size(t));
      H5Aread(a, t, out.data());
      while (!out.empty() && out.back() == '\0') out.pop_back();
      H5Tclose(t);
      H5Aclose(a);
    }
    H5Dclose(ds);
  }
  H5Fclose(f);
  return out;
}

void write_arrays_atomically(const std::string& path, const std::vector<NamedArray>& arrays,
                             const std::vector<std::pair<std::string, std::string>>& attributes) {
  Silence quiet;
  const std::string tmp = path + ".tmp";
  hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) throw IoError(tmp + ": cannot create HDF5 file (directory missing, unwritable or disk full)");
  bool ok = true;
  for (const auto& [k, v] : attributes) set_string_attribute(f, k, v);
  for (const auto& a : arrays) {
    hsize_t n = a.values.size();
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t ds = H5Dcreate2(f, a.name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && ds >= 0 && (n == 0 || H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, a.values.data()) >= 0);
    if (ds >= 0) {
      set_string_attribute(ds, "unit", a.unit);
      H5Dclose(ds);
    }
    H5Sclose(sp);
  }
  ok = ok && H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0;
  ok = (H5Fclose(f) >= 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw IoError(path + ": writing failed (disk full?); nothing was left behind");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot rename the finished file into place: " + ec.message());
  }
}

}  // namespace io
