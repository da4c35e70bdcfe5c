#pragma once
// The generated report: per study a Markdown section (DIR/NAME.md) computed from its rows, and
// DIR/report.md, the sections of every study present in DIR in the order of all_studies().
#include <string>

#include "study_table.hpp"

namespace accuracy {

std::string report_section(const StudyResult& s, Mode mode, const std::string& machine);
void write_report(const std::string& dir);

}  // namespace accuracy
