// simulate --scene FILE --out DIR [--force] [--no-plots]
// The generic scene runner: loads and validates a scene, runs whatever it enables, writes the
// HDF5 time series and final fields under DIR, and plots them. On bad input it exits 2 and writes
// nothing; a run that goes numerically wrong exits 3 with where and why.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "coupling/progress.hpp"
#include "coupling/simulation.hpp"
#include "io/output_dir.hpp"
#include "io/time_series.hpp"
#include "io/vdb_frames.hpp"
#include "lbm/units.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int sig) { g_stop = sig; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"simulate: run a debris-flow engine scene (TOML) and write its outputs"};
  std::string scene_path, out;
  bool force = false, no_plots = false;
  app.add_option("--scene", scene_path, "scene file (TOML), see docs/scene_schema.md")->required();
  app.add_option("--out", out, "output directory (must not exist or be empty, unless --force)")->required();
  app.add_flag("--force", force, "overwrite a non-empty output directory");
  app.add_flag("--no-plots", no_plots, "skip the PNG plots");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit makes writes fail (reported) instead of killing us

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
  const lbm::UnitConverter uc = sim->has_fluid() ? sim->units() : lbm::UnitConverter(1.0, sim->dem_dt(), 1.0);
  std::fprintf(stderr, "simulate: scene '%s' (%s), %ld steps\n", sc.name.c_str(), scene_path.c_str(), sim->total_steps());
  if (sim->has_fluid())
    std::fprintf(stderr, "  fluid: %zu cells, dx = %g m, dt = %g s, %.1f MB; %s\n", sim->cells(), uc.dx(), uc.dt(),
                 sim->memory_bytes() / 1e6, sim->stability().summary().c_str());
  if (sim->has_particles())
    std::fprintf(stderr, "  particles: %s; DEM dt = %g s\n", sim->packing_report().c_str(), sim->dem_dt());

  std::vector<io::TimeSeriesWriter::Column> cols = {
      {"time", "s", "simulated time"},
      {"kinetic_energy", "J", "kinetic energy of the fluid"},
      {"mean_velocity_x", "m/s", "mean u_x over the fluid cells"},
      {"max_speed", "m/s", "largest fluid speed"},
      {"mass_error", "1", "relative change of the fluid mass"},
      {"wall_time", "s", "wall-clock time since the start"}};
  for (const auto& w : sim->wall_names())
    for (const char* ax : {"x", "y", "z"}) cols.push_back({"force_" + w + "_" + ax, "N", "fluid force on wall " + w});
  if (sim->has_fluid()) {
    cols.push_back({"front_x_liquid", "m", "free surface: farthest cell with fill >= 1/2"});
    cols.push_back({"tau_capped", "1", "cells at the viscosity cap (unyielded) in the last step"});
    cols.push_back({"tau_clamped", "1", "cells whose tau was clamped to the collision model's range"});
  }
  if (sim->has_particles()) {
    cols.push_back({"kinetic_energy_solid", "J", "kinetic energy of the particles"});
    cols.push_back({"particles", "1", "particles present"});
    cols.push_back({"broken_volume", "m^3", "volume of broken particles"});
    cols.push_back({"solid_volume", "m^3", "volume of the particles present"});
    cols.push_back({"front_x", "m", "granular front: largest particle x"});
    for (const auto& w : sim->solid_wall_names())
      for (const char* ax : {"x", "y", "z"}) cols.push_back({"solid_force_" + w + "_" + ax, "N", "particle contact force on wall " + w});
  }
  const std::string series_path = out + "/series.h5";
  int status = 0;
  try {
    io::TimeSeriesWriter series(series_path, cols, {{"scene", sc.name}, {"scene_file", scene_path}});
    coupling::Progress progress(sc.time.end, sim->has_fluid() ? "MLUPS" : "M particle-steps/s");
    const long every = std::max(1L, long(std::llround(uc.time_to_steps(sc.output.interval))));
    auto write_record = [&] {
      const auto r = sim->record();
      std::vector<double> row = {r.time, r.kinetic_energy, r.mean_velocity_x, r.max_speed, r.mass_error, progress.elapsed()};
      for (const auto& f : r.wall_forces) row.insert(row.end(), f.begin(), f.end());
      if (sim->has_fluid()) row.insert(row.end(), {r.front_x_liquid, r.tau_capped, r.tau_clamped});
      if (sim->has_particles()) {
        row.insert(row.end(), {r.kinetic_energy_solid, r.particles, r.broken_volume, r.solid_volume, r.front_x});
        for (const auto& f : r.solid_wall_forces) row.insert(row.end(), f.begin(), f.end());
      }
      series.append(row);
      char extra[128];
      if (sim->has_fluid())
        std::snprintf(extra, sizeof extra, "u_max %.3g m/s | mass err %.1e | tau clamped %.0f", r.max_speed, r.mass_error,
                      r.tau_clamped);
      else
        std::snprintf(extra, sizeof extra, "%.0f particles | front %.3f m | KE %.3g J", r.particles, r.front_x,
                      r.kinetic_energy_solid);
      progress.update(r.time, double(sim->cells()) * double(sim->steps_done()), extra,
                      sim->steps_done() == sim->total_steps());
    };
    const double frame_dt = sc.particles.frame_interval > 0 ? sc.particles.frame_interval : sc.time.end / 10.0;
    int frame_no = 0;
    double next_frame = 0.0;
    auto write_frame = [&] {
      if (!sim->has_particles() || sim->time() + 1e-12 < next_frame) return;
      const auto f = sim->particle_frame();
      char name[64];
      std::snprintf(name, sizeof name, "/particles_%04d.h5", frame_no++);
      io::write_arrays_atomically(out + name, {{"x", "m", f.x}, {"y", "m", f.y}, {"z", "m", f.z}, {"radius", "m", f.radius},
                                               {"vx", "m/s", f.vx}, {"vy", "m/s", f.vy}, {"vz", "m/s", f.vz}, {"type", "1", f.type}},
                                  {{"time", std::to_string(sim->time())}, {"types", "0 unbreakable, 1 breakable"}});
      next_frame += frame_dt;
    };
    int vdb_no = 0;
    double next_vdb = 0.0;
    auto write_vdb = [&] {
      if (!sim->has_free_surface() || !sc.output.frames || sim->time() + 1e-12 < next_vdb) return;
      const auto ff = sim->fluid_frame();
      io::VdbFrame v;
      v.voxel_size = ff.dx;
      v.origin = ff.origin;
      v.voxels = ff.ijk;
      v.time = sim->time();
      v.add_scalar("fill", ff.fill);
      v.add_scalar("density", ff.density, "kg/m^3");
      v.add_vector("velocity", ff.velocity, "m/s");
      v.metadata.push_back({"scene", sc.name});
      std::filesystem::create_directories(out + "/frames");
      char name[64];
      std::snprintf(name, sizeof name, "/frames/fluid_%04d.vdb", vdb_no++);
      try {
        io::write_vdb_frame(out + name, v);
      } catch (const io::VdbError& e) {
        throw io::IoError(e.what());
      }
      next_vdb += sc.output.frame_interval;
    };
    try {
      write_record();
      write_frame();
      write_vdb();
      std::signal(SIGINT, on_signal);
      std::signal(SIGTERM, on_signal);
      while (sim->steps_done() < sim->total_steps()) {
        if (g_stop) {  // Ctrl-C / SIGTERM: the step is finished; record it and stop cleanly
          write_record();
          progress.finish();
          std::fprintf(stderr,
                       "simulate: stopped by signal %d at t = %g s (step %ld of %ld); the outputs so far are complete in %s. "
                       "Resuming is not available yet: rerun with --force to start again.\n",
                       int(g_stop), sim->time(), sim->steps_done(), sim->total_steps(), out.c_str());
          status = 130;
          break;
        }
        sim->step();
        if (sim->steps_done() % every == 0 || sim->steps_done() == sim->total_steps()) write_record();
        write_frame();
        write_vdb();
      }
    } catch (const coupling::WatchdogError& e) {
      progress.finish();
      std::fprintf(stderr, "simulate: run stopped: %s\n  the series up to here is in %s\n", e.what(), series_path.c_str());
      status = 3;
    }
    progress.finish();
    series.close();
    if (status == 0 && sc.output.profile && sim->has_fluid()) {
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
    std::fflush(stderr);
    // The HDF5 library's exit handlers would retry the failed writes and may crash: leave now.
    std::_Exit(4);
  }
  std::fprintf(stderr, "simulate: outputs in %s (series.h5, profile.h5, scene.toml)\n", out.c_str());
  if (!no_plots && status == 0) {
    const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 " DEBRIS_APPS_DIR "/simulate/plot_run.py '" + out + "'";
    if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "simulate: plotting failed (outputs are complete)\n");
  }
  return status;
}
