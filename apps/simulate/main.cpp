// simulate --scene FILE --out DIR [--force] [--no-plots]
// The generic scene runner: loads and validates a scene, runs whatever it enables, writes the
// HDF5 time series and final fields under DIR, and plots them. On bad input it exits 2 and writes
// nothing; a run that goes numerically wrong exits 3 with where and why.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "coupling/progress.hpp"
#include "coupling/simulation.hpp"
#include "io/output_dir.hpp"
#include "io/time_series.hpp"

int main(int argc, char** argv) {
  CLI::App app{"simulate: run a debris-flow engine scene (TOML) and write its outputs"};
  std::string scene_path, out;
  bool force = false, no_plots = false;
  app.add_option("--scene", scene_path, "scene file (TOML), see docs/scene_schema.md")->required();
  app.add_option("--out", out, "output directory (must not exist or be empty, unless --force)")->required();
  app.add_flag("--force", force, "overwrite a non-empty output directory");
  app.add_flag("--no-plots", no_plots, "skip the PNG plots");
  CLI11_PARSE(app, argc, argv);

  std::unique_ptr<coupling::Simulation> sim;
  try {
    const scene::Scene sc = scene::load_scene(scene_path);
    sim = std::make_unique<coupling::Simulation>(sc);
    io::prepare_output_dir(out, force);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simulate: error: %s\n", e.what());
    return 2;
  }
  const auto& sc = sim->scene();
  const auto& uc = sim->units();
  std::fprintf(stderr, "simulate: scene '%s' (%s)\n  %zu fluid cells, dx = %g m, dt = %g s, %ld steps, %.1f MB\n  %s\n",
               sc.name.c_str(), scene_path.c_str(), sim->cells(), uc.dx(), uc.dt(), sim->total_steps(),
               sim->memory_bytes() / 1e6, sim->stability().summary().c_str());

  std::vector<io::TimeSeriesWriter::Column> cols = {
      {"time", "s", "simulated time"},
      {"kinetic_energy", "J", "kinetic energy of the fluid"},
      {"mean_velocity_x", "m/s", "mean u_x over the fluid cells"},
      {"max_speed", "m/s", "largest fluid speed"},
      {"mass_error", "1", "relative change of the fluid mass"},
      {"wall_time", "s", "wall-clock time since the start"}};
  for (const auto& w : sim->wall_names())
    for (const char* ax : {"x", "y", "z"}) cols.push_back({"force_" + w + "_" + ax, "N", "fluid force on wall " + w});
  const std::string series_path = out + "/series.h5";
  int status = 0;
  try {
    io::TimeSeriesWriter series(series_path, cols, {{"scene", sc.name}, {"scene_file", scene_path}});
    coupling::Progress progress(sc.time.end);
    const long every = std::max(1L, long(std::llround(uc.time_to_steps(sc.output.interval))));
    auto write_record = [&] {
      const auto r = sim->record();
      std::vector<double> row = {r.time, r.kinetic_energy, r.mean_velocity_x, r.max_speed, r.mass_error, progress.elapsed()};
      for (const auto& f : r.wall_forces) row.insert(row.end(), f.begin(), f.end());
      series.append(row);
      char extra[128];
      std::snprintf(extra, sizeof extra, "u_max %.3g m/s | mass err %.1e", r.max_speed, r.mass_error);
      progress.update(r.time, double(sim->cells()) * double(sim->steps_done()), extra,
                      sim->steps_done() == sim->total_steps());
    };
    try {
      write_record();
      while (sim->steps_done() < sim->total_steps()) {
        sim->step();
        if (sim->steps_done() % every == 0 || sim->steps_done() == sim->total_steps()) write_record();
      }
    } catch (const coupling::WatchdogError& e) {
      progress.finish();
      std::fprintf(stderr, "simulate: run stopped: %s\n  the series up to here is in %s\n", e.what(), series_path.c_str());
      status = 3;
    }
    progress.finish();
    series.close();
    if (status == 0 && sc.output.profile) {
      const auto p = sim->profile();
      io::write_arrays_atomically(out + "/profile.h5", {{"z", "m", p.z}, {"u_x", "m/s", p.u_x}},
                                  {{"scene", sc.name}, {"time", std::to_string(sim->time())}});
    }
    std::ifstream in(scene_path);
    std::stringstream copy;
    copy << in.rdbuf();
    io::write_text_atomically(out + "/scene.toml", copy.str());
  } catch (const io::IoError& e) {
    std::fprintf(stderr, "simulate: output error: %s\n", e.what());
    return 4;
  }
  std::fprintf(stderr, "simulate: outputs in %s (series.h5, profile.h5, scene.toml)\n", out.c_str());
  if (!no_plots && status == 0) {
    const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 " DEBRIS_APPS_DIR "/simulate/plot_run.py '" + out + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "simulate: plotting failed (outputs are complete)\n");
  }
  return status;
}
