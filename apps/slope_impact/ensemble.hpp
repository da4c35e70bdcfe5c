#pragma once
// Ensembles of slope-impact runs (issue 24): a chaotic run is one realisation, so a sweep runs each
// case N times (packing seeds s, s+1, ..., s+N-1) and reports every figure of the case summary as
// the mean over the realisations with its standard error, SE = sd / sqrt(n) (sample sd, n the
// realisations where the figure exists; no SE from one).
//   DIR/case_C/rK/           one realisation (summary.csv, series.h5, plots)
//   DIR/sweep_summary.csv    a row per case: case, label, realisations, then for each figure F of
//                            summary.csv the columns F and F_se
//   DIR/sweep_summary.json   the same rows as objects
//   DIR/sweep_realisations.csv  a row per realisation: case, realisation, seed, then summary.csv's row
//   DIR/sweep_alpha_fit.json seed Eq. 6 fitted over every realisation's (Fr, alpha)
#include <string>
#include <vector>

#include "case_summary.hpp"

namespace slope {

struct Realisation {
  int case_id = 0, index = 0;  // index 1..N
  unsigned long long seed = 0;
  std::string label;
  SummaryFields fields;        // summary_fields() of its CaseSummary, or read back from its summary.csv
};

// A finished realisation's DIR/summary.csv read back (a resumed sweep). Throws io::IoError naming the
// file when it is missing, damaged, or written with other figures than this build's.
SummaryFields read_summary_csv(const std::string& path);

struct EnsembleRow {
  int case_id = 0;
  std::string label;
  int realisations = 0;
  std::vector<std::string> names;   // the figures, in summary.csv's order ("case" left out)
  std::vector<double> mean, se;     // NaN where no realisation has the figure / fewer than two do
};

// Rows in the order the cases first appear.
std::vector<EnsembleRow> ensemble_rows(const std::vector<Realisation>& runs);

// Writes DIR/sweep_summary.csv/.json, sweep_realisations.csv and sweep_alpha_fit.json (atomically).
void write_ensemble(const std::string& dir, const std::vector<Realisation>& runs);

}  // namespace slope
