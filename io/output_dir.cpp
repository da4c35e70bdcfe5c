#include "io/output_dir.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;

namespace io {

void prepare_output_dir(const std::string& dir, bool force) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw IoError(dir + ": exists and is not a directory; choose another --out");
    if (!fs::is_empty(dir, ec) && !force)
      throw IoError(dir + ": output directory exists and is not empty; nothing was written. Use --force to overwrite it, "
                          "or choose another --out");
  } else {
    fs::create_directories(dir, ec);
    if (ec) throw IoError(dir + ": cannot create the output directory: " + ec.message());
  }
  const std::string probe = dir + "/.write_probe";
  {
    std::ofstream f(probe);
    f << "probe";
    f.flush();
    if (!f) {
      std::remove(probe.c_str());
      throw IoError(dir + ": output directory is not writable (permissions or disk full)");
    }
  }
  std::remove(probe.c_str());
}

void write_text_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f << text;
    f.flush();
    if (!f) {
      f.close();
      std::remove(tmp.c_str());
      throw IoError(path + ": write failed (disk full or unwritable); nothing was left behind");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw IoError(path + ": cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace io
