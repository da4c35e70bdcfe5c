// dam_break --scene FILE --out DIR [--force] [--cells-per-width N] [--no-plot]
// Runs the Martin & Moyce (1952) dam break (default scene data/scenes/dam_break_martin_moyce.toml)
// and writes into DIR: front.csv (T,Z), height.csv (tau,H), series.h5 (the same series and the
// invariants, appended during the run), frames/frame_NNNNNN.vdb (fill, velocity in m/s), summary.txt
// and, through plot_dam_break.py, front.png and height.png against the reference.
// Nothing is written on bad input; an existing non-empty DIR is refused unless --force.
#include <CLI/CLI.hpp>

#include "apps/cli_parse.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "coupling/scene_free_surface.hpp"
#include "io/time_series.hpp"
#include "io/vdb_frames.hpp"
#include "io/xdmf_frames.hpp"
#include "io/csv_columns.hpp"
#include "apps/frame_export/frame_export.hpp"
#include "lbm/free_surface/dam_break.hpp"

namespace fsys = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"Martin & Moyce (1952) dam break on the free-surface LBM"};
  std::string scene_path = std::string(DEBRIS_SOURCE_DIR) + "/data/scenes/dam_break_martin_moyce.toml", out;
  bool force = false, no_plot = false;
  int cells = 0;
  app.add_option("--scene", scene_path, "scene file (TOML)");
  app.add_option("--out", out, "output directory")->required();
  app.add_flag("--force", force, "write into an existing non-empty output directory");
  app.add_option("--cells-per-width", cells, "override dam_break.cells_per_width (a/dx)");
  app.add_flag("--no-plot", no_plot, "skip the PNG plots");
  if (const int rc = apps::parse_command_line(app, argc, argv); rc >= 0) return rc;

  scene::DamBreakScene sc;
  std::vector<std::array<double, 2>> ref_front, ref_height;
  try {
    sc = scene::load_dam_break_scene(scene_path, DEBRIS_SOURCE_DIR);
    if (cells > 0) sc.setup.cells_per_a = cells;
    ref_front = lbm::fs::read_reference(sc.front_csv, sc.front_dataset, "T", "Z");
    ref_height = lbm::fs::read_reference(sc.height_csv, sc.height_dataset, "tau", "H");
    // Stability is checked before anything is written.
    const auto uc = lbm::fs::dam_break_units(sc.setup);
    const auto rep = lbm::check_stability(uc, sc.setup.viscosity / sc.setup.density, sc.setup.max_velocity, sc.setup.model,
                                          sc.setup.smagorinsky);
    std::printf("dam_break: %s\n  dx = %g m, dt = %g s, %s%s\n", sc.name.c_str(), uc.dx(), uc.dt(), rep.summary().c_str(),
                sc.setup.smagorinsky ? ", Smagorinsky LES" : "");
  } catch (const std::exception& e) {
    std::cerr << "dam_break: " << e.what() << "\n";
    return 2;
  }
  if (fsys::exists(out)) {
    if (!fsys::is_directory(out)) { std::cerr << "dam_break: --out " << out << " exists and is not a directory\n"; return 2; }
    if (!fsys::is_empty(out) && !force) {
      std::cerr << "dam_break: output directory " << out << " is not empty; use --force to write into it\n";
      return 2;
    }
  }
  try {
    fsys::create_directories(fsys::path(out) / "frames");
    const double n = std::sqrt(sc.setup.n2);
    std::vector<io::TimeSeriesWriter::Column> series_cols = {{"t", "s", "time"},
                                 {"T", "1", "n t sqrt(g/a)"},
                                 {"Z", "1", "surge front z/a"},
                                 {"tau", "1", "t sqrt(g/a)"},
                                 {"H", "1", "residual height h/(n^2 a)"},
                                 {"mass_drift", "1", "relative total mass change incl. excess in flight"},
                                 {"liquid_cells", "1", ""},
                                 {"interface_cells", "1", ""},
                                 {"liquid_touching_gas", "1", "invariant: must be 0"},
                                 {"max_speed", "m/s", "over liquid+interface cells"},
                                 {"clamped_cells", "1", "liquid+interface cells whose tau was clamped to [rheology.tau_min, tau_max]"}};
    for (std::size_t k = 0; k < sc.gauge_columns.size(); ++k)  // [[probe]] gauges, the mean over the span
      series_cols.push_back({sc.gauge_columns[k], sc.gauge_units[k], "[[probe]] gauge (level: sum of fill; p: gauge pressure; u: velocity)"});
    io::TimeSeriesWriter series((fsys::path(out) / "series.h5").string(), series_cols,
                                {{"scene", sc.file}, {"case", "Martin & Moyce 1952, n^2 = " + std::to_string(sc.setup.n2)}});
    io::CsvColumns probes_csv;  // [[probe]] gauges
    if (!sc.gauge_columns.empty())
      probes_csv = io::CsvColumns((fsys::path(out) / "probes.csv").string(), sc.gauge_columns, sc.gauge_units);
    std::ofstream front((fsys::path(out) / "front.csv").string()), height((fsys::path(out) / "height.csv").string());
    front << "T,Z\n";
    height << "tau,H\n";
    int frame_no = 0;
    const auto res = lbm::fs::run_dam_break(
        sc.setup,
        [&](const lbm::fs::DamBreakSample& m) {
          std::vector<double> row = {m.t, m.T, m.Z, m.tau, m.H, m.mass_drift, double(m.liquid), double(m.interface),
                                     double(m.liquid_touching_gas), m.max_speed, double(m.clamped)};
          row.insert(row.end(), m.gauge_values.begin(), m.gauge_values.end());
          series.append(row);
          front << m.T << "," << m.Z << "\n";
          height << m.tau << "," << m.H << "\n";
          front.flush();
          height.flush();
          if (!sc.gauge_columns.empty()) probes_csv.row(m.t, m.gauge_values);
          if (m.step % 500 == 0)
            std::printf("  step %6ld  T %.3f  Z %.3f  H %.3f  mass drift %.2e  max speed %.2f m/s\n", m.step, m.T, m.Z, m.H,
                        m.mass_drift, m.max_speed);
        },
        [&](const lbm::fs::DamBreakSample& m, const lbm::fs::ActiveCells& a) {
          io::VdbFrame f;
          f.voxel_size = a.dx;
          f.origin = a.origin;
          f.time = m.t;
          f.voxels = a.ijk;
          f.add_scalar("fill", a.fill);
          f.add_vector("velocity", a.velocity, "m/s");
          f.add_scalar("density", a.density, "kg/m^3");
          f.metadata.push_back({"T", std::to_string(m.T)});
          char name[64];
          std::snprintf(name, sizeof name, "frame_%06d.vdb", frame_no);
          io::write_vdb_frame((fsys::path(out) / "frames" / name).string(), f);
          coupling::FluidFrame ff;  // the same cells for ParaView (frames.xdmf over frames/fields_NNNN.h5)
          ff.dx = a.dx;
          ff.origin = a.origin;
          ff.ijk = a.ijk;
          ff.fill = a.fill;
          ff.density = a.density;
          ff.velocity = a.velocity;
          std::vector<io::FrameArray> arrays;
          frames::append_fluid_mesh(arrays, ff, {1, 0, 0, 0, 1, 0, 0, 0, 1});  // a flat tank: channel = world
          std::snprintf(name, sizeof name, "fields_%04d.h5", frame_no++);
          io::write_frame_file((fsys::path(out) / "frames" / name).string(), m.t, arrays);
          io::write_xdmf_index((fsys::path(out) / "frames.xdmf").string(), (fsys::path(out) / "frames").string());
        });
    series.close();
    std::vector<std::array<double, 2>> zc, hc;
    for (const auto& m : res.samples) { zc.push_back({m.T, m.Z}); hc.push_back({m.tau, m.H}); }
    const double ez = lbm::fs::rms_error(zc, ref_front, sc.compare_T_max, sc.gate_delay_T);
    const double ez0 = lbm::fs::rms_error(zc, ref_front, sc.compare_T_max, 0.0);
    const double eh = lbm::fs::rms_error(hc, ref_height, sc.compare_T_max / n, sc.gate_delay_T / n);
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "%s\nRMS error of Z vs %s over T <= %g (gate delay %.3f in T): %.4f (without delay: %.4f)\n"
                  "RMS error of H vs %s over the same times: %.4f\nframes written: %d\n",
                  res.summary().c_str(), sc.front_dataset.c_str(), sc.compare_T_max, sc.gate_delay_T, ez, ez0,
                  sc.height_dataset.c_str(), eh, frame_no);
    std::printf("%s", buf);
    std::ofstream((fsys::path(out) / "summary.txt").string()) << buf;
    if (!no_plot) {
      const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 " + std::string(DEBRIS_SOURCE_DIR) + "/apps/dam_break/plot_dam_break.py '" +
                              out + "' '" + sc.front_csv + "' '" + sc.height_csv + "' " + std::to_string(sc.gate_delay_T) + " " +
                              sc.front_dataset + " " + sc.height_dataset + " " + std::to_string(n);
      if (std::system(cmd.c_str()) != 0) std::cerr << "dam_break: plotting failed (series are written)\n";
    }
    return res.finite ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "dam_break: " << e.what() << "\n";
    return 1;
  }
}
