#pragma once
// The studies of issue 8 (docs/accuracy_cost.md). Each runs its settings on this machine and
// returns the table; `quick` is the CI subset, `full` the documented one.
#include <functional>
#include <string>
#include <vector>

#include "study_table.hpp"

namespace accuracy {

StudyResult study_dam_break(Mode mode);     // Martin & Moyce: a/dx, float/double, BGK/TRT (+LES)
StudyResult study_mach(Mode mode);          // the dam break at lattice velocity 0.05, 0.1, 0.2
StudyResult study_bingham(Mode mode);       // Bingham Poiseuille against the analytic profile
StudyResult study_drag(Mode mode);          // Zick & Homsy drag against the sphere diameter in cells
StudyResult study_dem_stiffness(Mode mode); // granular collapse against Young's modulus scale
StudyResult study_subcycling(Mode mode);    // DEM sub-steps per fluid step on a sphere settling onto the bed
StudyResult study_slope(Mode mode);         // the slope impact (case 6) against the lattice spacing

struct StudyEntry {
  std::string name;
  std::function<StudyResult(Mode)> run;
};
const std::vector<StudyEntry>& all_studies();

// Progress of a study, one line per setting on stderr.
void progress(const std::string& study, const Row& row);

}  // namespace accuracy
