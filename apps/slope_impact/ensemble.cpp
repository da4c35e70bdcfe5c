#include "ensemble.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "coupling/analysis/power_law_fit.hpp"
#include "io/output_dir.hpp"

namespace slope {

namespace {

std::string num(double v) { return std::isfinite(v) ? shortest_decimal(v) : ""; }
std::string json_num(double v) { return std::isfinite(v) ? num(v) : "null"; }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string tok; std::getline(ss, tok, ',');) out.push_back(tok);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

SummaryFields read_summary_csv(const std::string& path) {
  std::ifstream in(path);
  std::string header, row;
  if (!in || !std::getline(in, header) || !std::getline(in, row))
    throw io::IoError(path + ": missing or incomplete (a realisation's summary: header and one row)");
  // the row starts with the quoted label; the figures follow
  const auto close = row.size() > 1 && row[0] == '"' ? row.find('"', 1) : std::string::npos;
  if (close == std::string::npos || close + 1 >= row.size() || row[close + 1] != ',')
    throw io::IoError(path + ": damaged row (expected \"label\",figures...)");
  const auto names = split(header), values = split(row.substr(close + 2));
  const SummaryFields expect = summary_fields(CaseSummary{});
  if (names.size() != expect.size() + 1 || values.size() != expect.size())
    throw io::IoError(path + ": " + std::to_string(values.size()) + " figures, this build writes " + std::to_string(expect.size()) +
                      " (written by another version: rerun it, or start the sweep anew with --force)");
  SummaryFields f;
  for (std::size_t k = 0; k < expect.size(); ++k) {
    if (names[k + 1] != expect[k].first)
      throw io::IoError(path + ": column " + std::to_string(k + 2) + " is '" + names[k + 1] + "', this build writes '" +
                        expect[k].first + "' (another version: rerun it, or start the sweep anew with --force)");
    char* end = nullptr;
    const double v = values[k].empty() ? std::nan("") : std::strtod(values[k].c_str(), &end);
    if (!values[k].empty() && *end != '\0') throw io::IoError(path + ": '" + values[k] + "' of " + names[k + 1] + " is not a number");
    f.emplace_back(expect[k].first, v);
  }
  return f;
}

std::vector<EnsembleRow> ensemble_rows(const std::vector<Realisation>& runs) {
  std::vector<EnsembleRow> rows;
  for (const auto& r : runs) {
    bool seen = false;
    for (const auto& e : rows) seen |= e.case_id == r.case_id;
    if (seen) continue;
    EnsembleRow e;
    e.case_id = r.case_id;
    e.label = r.label;
    std::vector<const SummaryFields*> members;
    for (const auto& m : runs)
      if (m.case_id == r.case_id) members.push_back(&m.fields);
    e.realisations = int(members.size());
    for (std::size_t k = 0; k < r.fields.size(); ++k) {
      if (r.fields[k].first == "case") continue;
      double sum = 0.0;
      int n = 0;
      for (const auto* m : members)
        if (std::isfinite((*m)[k].second)) { sum += (*m)[k].second; ++n; }
      const double mean = n > 0 ? sum / n : std::nan("");
      double ss = 0.0;
      for (const auto* m : members)
        if (std::isfinite((*m)[k].second)) ss += ((*m)[k].second - mean) * ((*m)[k].second - mean);
      e.names.push_back(r.fields[k].first);
      e.mean.push_back(mean);
      e.se.push_back(n > 1 ? std::sqrt(ss / (n - 1) / n) : std::nan(""));
    }
    rows.push_back(std::move(e));
  }
  return rows;
}

void write_ensemble(const std::string& dir, const std::vector<Realisation>& runs) {
  if (runs.empty()) return;
  const auto rows = ensemble_rows(runs);
  std::string csv = "case,label,realisations", json = "[\n";
  for (const auto& n : rows.front().names) csv += "," + n + "," + n + "_se";
  csv += "\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& e = rows[r];
    csv += std::to_string(e.case_id) + ",\"" + e.label + "\"," + std::to_string(e.realisations);
    json += "  {\"case\": " + std::to_string(e.case_id) + ", \"label\": \"" + e.label + "\", \"realisations\": " +
            std::to_string(e.realisations);
    for (std::size_t k = 0; k < e.names.size(); ++k) {
      csv.append(1, ',').append(num(e.mean[k])).append(1, ',').append(num(e.se[k]));  // appends: GCC 12 warns falsely on "," + string
      json += ",\n   \"" + e.names[k] + "\": " + json_num(e.mean[k]) + ", \"" + e.names[k] + "_se\": " + json_num(e.se[k]);
    }
    csv += "\n";
    json += r + 1 < rows.size() ? "},\n" : "}\n";
  }
  io::write_text_atomically(dir + "/sweep_summary.csv", csv);
  io::write_text_atomically(dir + "/sweep_summary.json", json + "]\n");

  std::string each = "case,realisation,seed,label";
  for (const auto& [k, v] : runs.front().fields)
    if (k != "case") each += "," + k;
  each += "\n";
  std::vector<double> fr, al, frb, alb;
  for (const auto& r : runs) {
    each += std::to_string(r.case_id) + "," + std::to_string(r.index) + "," + std::to_string(r.seed) + ",\"" + r.label + "\"";
    for (const auto& [k, v] : r.fields) {
      if (k != "case") each.append(1, ',').append(num(v));
      if (k == "Fr") fr.push_back(v);
      if (k == "alpha") al.push_back(v);
      if (k == "Fr_bulk") frb.push_back(v);
      if (k == "alpha_bulk") alb.push_back(v);
    }
    each += "\n";
  }
  io::write_text_atomically(dir + "/sweep_realisations.csv", each);
  // seed Eq. 6 over every realisation, beside Cui et al. (2015): alpha = 5.3 Fr^-1.5
  auto fit_json = [](const char* name, const analysis::PowerLawFit& f) {
    return "  \"" + std::string(name) + "\": {\"points\": " + std::to_string(f.n) + ", \"a\": " + json_num(f.a) + ", \"a_95\": [" +
           json_num(f.a_lo) + ", " + json_num(f.a_hi) + "], \"b\": " + json_num(f.b) + ", \"b_95\": [" + json_num(f.b_lo) + ", " +
           json_num(f.b_hi) + "], \"r2_loglog\": " + json_num(f.r2) + "}";
  };
  io::write_text_atomically(dir + "/sweep_alpha_fit.json",
                            "{\n  \"model\": \"alpha = a Fr^b (seed Eq. 6), least squares in log-log over every realisation, "
                            "95% intervals (Student t)\",\n  \"cui_2015\": {\"a\": 5.3, \"b\": -1.5},\n" +
                                fit_json("surge", analysis::fit_power_law(fr, al)) + ",\n" +
                                fit_json("bulk", analysis::fit_power_law(frb, alb)) + "\n}\n");
}

}  // namespace slope
