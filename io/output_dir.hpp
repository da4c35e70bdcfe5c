#pragma once
// The output directory of a run: refused if it exists and is not empty unless forced, created
// otherwise, checked for writability before the run starts (not after hours of work).
#include <string>

#include "io/time_series.hpp"

namespace io {

// Throws IoError with what to do (use --force, pick another directory, fix permissions).
void prepare_output_dir(const std::string& dir, bool force);

// Writes a small text file atomically (temporary name, flush, rename).
void write_text_atomically(const std::string& path, const std::string& text);

}  // namespace io
