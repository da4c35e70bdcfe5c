#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace io {

namespace {

constexpr const char* kCompleteMark = "checkpoint_complete";
constexpr std::uint32_t kFormat = 1;

struct QuietHdf5 {  // HDF5 prints its error stack by default; errors here become IoError/StateError
  H5E_auto2_t fn;
  void* data;
  QuietHdf5() { H5Eget_auto2(H5E_DEFAULT, &fn, &data); H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
  ~QuietHdf5() { H5Eset_auto2(H5E_DEFAULT, fn, data); }
};

hid_t native(ElementType t) {
  switch (t) {
    case ElementType::f32: return H5T_NATIVE_FLOAT;
    case ElementType::f64: return H5T_NATIVE_DOUBLE;
    case ElementType::i8: return H5T_NATIVE_INT8;
    case ElementType::u8: return H5T_NATIVE_UINT8;
    case ElementType::i16: return H5T_NATIVE_INT16;
    case ElementType::u16: return H5T_NATIVE_UINT16;
    case ElementType::i32: return H5T_NATIVE_INT32;
    case ElementType::u32: return H5T_NATIVE_UINT32;
    case ElementType::i64: return H5T_NATIVE_INT64;
    case ElementType::u64: return H5T_NATIVE_UINT64;
  }
  return H5T_NATIVE_UINT8;
}

std::size_t element_size(ElementType t) { return H5Tget_size(native(t)); }

// Same class, size and signedness (the stored type is the writer's native type).
bool same_type(hid_t stored, ElementType t) {
  const hid_t want = native(t);
  if (H5Tget_class(stored) != H5Tget_class(want) || H5Tget_size(stored) != H5Tget_size(want)) return false;
  return H5Tget_class(want) != H5T_INTEGER || H5Tget_sign(stored) == H5Tget_sign(want);
}

bool fsync_path(const std::string& p, int flags) {
  const int fd = ::open(p.c_str(), flags);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  return (::close(fd) == 0) && ok;
}

}  // namespace

struct CheckpointWriter::Impl {
  hid_t file = -1, lcpl = -1;
};

CheckpointWriter::CheckpointWriter(const std::string& path)
    : impl_(std::make_unique<Impl>()), path_(path), tmp_(path + ".tmp") {
  QuietHdf5 quiet;
  impl_->file = H5Fcreate(tmp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (impl_->file < 0)
    throw IoError(tmp_ + ": cannot create the checkpoint (directory missing, unwritable or disk full)");
  impl_->lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(impl_->lcpl, 1);
}

CheckpointWriter::~CheckpointWriter() {
  if (impl_->file >= 0) {
    QuietHdf5 quiet;
    H5Fclose(impl_->file);
    std::remove(tmp_.c_str());
  }
  if (impl_->lcpl >= 0) H5Pclose(impl_->lcpl);
}

void CheckpointWriter::fail(const std::string& what) {
  if (impl_->file >= 0) H5Fclose(impl_->file);
  impl_->file = -1;
  std::remove(tmp_.c_str());
  throw IoError(path_ + ": " + what + " (disk full, file-size limit or unwritable directory?); the previous checkpoints are untouched");
}

void CheckpointWriter::write_raw(const std::string& name, ElementType type, const void* data, std::size_t n) {
  if (impl_->file < 0) throw IoError(path_ + ": write of '" + name + "' after commit or failure");
  QuietHdf5 quiet;
  const hsize_t dims = n;
  const hid_t space = H5Screate_simple(1, &dims, nullptr);
  const hid_t ds = H5Dcreate2(impl_->file, name.c_str(), native(type), space, impl_->lcpl, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = ds >= 0 && (n == 0 || H5Dwrite(ds, native(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
  if (ds >= 0) H5Dclose(ds);
  H5Sclose(space);
  if (!ok) fail("cannot write dataset '" + name + "'");
  bytes_ += n * element_size(type);
}

void CheckpointWriter::write_text(const std::string& name, const std::string& text) { put(name, text.data(), text.size()); }

void CheckpointWriter::commit() {
  put_value("format_version", kFormat);
  put_value(kCompleteMark, std::uint8_t(1));  // a reader refuses files without it
  QuietHdf5 quiet;
  if (H5Fflush(impl_->file, H5F_SCOPE_GLOBAL) < 0) fail("flush failed");
  const herr_t closed = H5Fclose(impl_->file);
  impl_->file = -1;
  if (closed < 0 || !fsync_path(tmp_, O_RDONLY)) {
    std::remove(tmp_.c_str());
    throw IoError(path_ + ": closing or syncing the checkpoint failed (disk full?); the previous checkpoints are untouched");
  }
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) {
    std::remove(tmp_.c_str());
    throw IoError(path_ + ": cannot rename the finished checkpoint into place: " + ec.message());
  }
  const std::string dir = fs::path(path_).parent_path().string();
  fsync_path(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);  // the rename itself reaches the disk
}

struct CheckpointReader::Impl {
  hid_t file = -1;
};

CheckpointReader::CheckpointReader(const std::string& path) : impl_(std::make_unique<Impl>()), path_(path) {
  QuietHdf5 quiet;
  impl_->file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (impl_->file < 0) throw IoError(path + ": cannot open as an HDF5 checkpoint (missing or damaged)");
  if (!has(kCompleteMark) || value<std::uint8_t>(kCompleteMark) != 1) {
    H5Fclose(impl_->file);
    impl_->file = -1;
    throw IoError(path + ": not a complete checkpoint (no completion mark)");
  }
}

CheckpointReader::~CheckpointReader() {
  if (impl_->file >= 0) H5Fclose(impl_->file);
}

bool CheckpointReader::has(const std::string& name) const {
  QuietHdf5 quiet;
  // every prefix group must exist before H5Lexists may be asked about the full path
  for (std::size_t p = name.find('/'); p != std::string::npos; p = name.find('/', p + 1))
    if (H5Lexists(impl_->file, name.substr(0, p).c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Lexists(impl_->file, name.c_str(), H5P_DEFAULT) > 0;
}

std::size_t CheckpointReader::size(const std::string& name) const {
  if (!has(name)) throw StateError(path_ + ": checkpoint has no '" + name + "' (written by another scene or version?)");
  QuietHdf5 quiet;
  const hid_t ds = H5Dopen2(impl_->file, name.c_str(), H5P_DEFAULT);
  if (ds < 0) throw StateError(path_ + ": '" + name + "' is not a dataset");
  const hid_t sp = H5Dget_space(ds);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(sp, &n, nullptr);
  H5Sclose(sp);
  H5Dclose(ds);
  return std::size_t(n);
}

void CheckpointReader::read_raw(const std::string& name, ElementType type, void* data, std::size_t n) const {
  const std::size_t stored = size(name);
  if (stored != n)
    throw StateError(path_ + ": '" + name + "' holds " + std::to_string(stored) + " values, the scene needs " +
                     std::to_string(n) + " (checkpoint of another scene?)");
  QuietHdf5 quiet;
  const hid_t ds = H5Dopen2(impl_->file, name.c_str(), H5P_DEFAULT);
  const hid_t ft = H5Dget_type(ds);
  const bool type_ok = same_type(ft, type);
  H5Tclose(ft);
  const bool ok = type_ok && (n == 0 || H5Dread(ds, native(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0);
  H5Dclose(ds);
  if (!type_ok) throw StateError(path_ + ": '" + name + "' has another element type than expected");
  if (!ok) throw StateError(path_ + ": reading '" + name + "' failed (damaged file?)");
}

std::string CheckpointReader::read_text(const std::string& name) const {
  std::string s(size(name), '\0');
  get(name, s.data(), s.size());
  return s;
}

std::string checkpoint_file(const std::string& dir, long step) {
  char name[48];
  std::snprintf(name, sizeof name, "checkpoint_%012ld.h5", step);
  return (fs::path(dir) / name).string();
}

std::vector<std::string> list_checkpoints(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("checkpoint_", 0) == 0 && e.path().extension() == ".h5") out.push_back(e.path().string());
  }
  std::sort(out.rbegin(), out.rend());  // zero-padded steps: lexical order is step order
  return out;
}

void prune_checkpoints(const std::string& dir, int keep) {
  const auto all = list_checkpoints(dir);
  std::error_code ec;
  for (std::size_t k = std::size_t(std::max(keep, 0)); k < all.size(); ++k) fs::remove(all[k], ec);
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".tmp" && e.path().filename().string().rfind("checkpoint_", 0) == 0) fs::remove(e.path(), ec);
}

std::string latest_checkpoint(const std::string& dir) {
  std::string why;
  for (const auto& p : list_checkpoints(dir)) {
    try {
      CheckpointReader r(p);
      return p;
    } catch (const IoError& e) {
      why += std::string("\n  ") + e.what();
    }
  }
  throw IoError(dir + ": no complete checkpoint to resume from" + why);
}

}  // namespace io
