// simulate --scene FILE --out DIR [--force] [--no-plots]   |   simulate --resume DIR [--no-plots]
// The generic scene runner: loads and validates a scene, runs whatever it enables, writes the
// HDF5 time series and final fields under DIR, and plots them. On bad input it exits 2 and writes
// nothing; a run that goes numerically wrong exits 3 with where and why.
#include <CLI/CLI.hpp>

#include "apps/cli_parse.hpp"
#include <omp.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "apps/frame_export/frame_export.hpp"
#include "apps/frame_export/probe_log.hpp"
#include "coupling/progress.hpp"
#include "coupling/simulation.hpp"
#include "io/output_dir.hpp"
#include "io/time_series.hpp"
#include "lbm/units.hpp"
#include "run_checkpoints.hpp"

namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int sig) { g_stop = sig; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"simulate: run a debris-flow engine scene (TOML) and write its outputs"};
  std::string scene_path, out, resume;
  bool force = false, no_plots = false;
  double stop_at = 0;
  auto* scene_opt = app.add_option("--scene", scene_path, "scene file (TOML), see docs/scene_schema.md");
  auto* out_opt = app.add_option("--out", out, "output directory (must not exist or be empty, unless --force)");
  app.add_option("--resume", resume, "continue the run in DIR from its newest checkpoint (docs/reliability.md)")
      ->excludes(scene_opt)->excludes(out_opt);
  app.add_option("--stop-at", stop_at, "stop as on SIGTERM (checkpoint, exit 130) once the simulated time reaches this [s]");
  app.add_flag("--force", force, "overwrite a non-empty output directory");
  app.add_flag("--no-plots", no_plots, "skip the PNG plots");
  if (const int rc = apps::parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (resume.empty() && (scene_path.empty() || out.empty())) {
    std::fprintf(stderr, "simulate: error: give --scene FILE --out DIR, or --resume DIR\n");
    return 2;
  }
  std::signal(SIGXFSZ, SIG_IGN);  // a file-size limit makes writes fail (reported) instead of killing us
  std::signal(SIGINT, on_signal);   // from here on a stop request is served at the next step boundary
  std::signal(SIGTERM, on_signal);

  std::unique_ptr<coupling::Simulation> sim;
  coupling::RunState run;  // what a checkpoint holds besides the solvers
  try {
    if (!resume.empty()) {
      auto r = simulate_app::resume_run(resume);
      sim = std::move(r.sim);
      run = std::move(r.run);
      out = resume;
      scene_path = run.scene_file;
      std::fprintf(stderr, "simulate: resuming from %s (t = %g s, step %ld)\n", r.from.c_str(), sim->time(), sim->steps_done());
    } else {
      const scene::Scene sc = scene::load_scene(scene_path);
      sim = std::make_unique<coupling::Simulation>(sc);
      io::prepare_output_dir(out, force);
      std::filesystem::remove_all(simulate_app::checkpoint_dir(out));  // a forced rerun must not resume an older run
      run.scene_text = simulate_app::read_text_file(scene_path);
      run.scene_file = std::filesystem::absolute(scene_path).string();
    }
    std::filesystem::create_directories(simulate_app::checkpoint_dir(out));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "simulate: error: %s\n", e.what());
    return 2;
  }
  const auto& sc = sim->scene();
  const lbm::UnitConverter uc = sim->has_fluid() ? sim->units() : lbm::UnitConverter(1.0, sim->dem_dt(), 1.0);
  std::fprintf(stderr, "simulate: scene '%s' (%s), %ld steps, threads: %d%s\n", sc.name.c_str(), scene_path.c_str(),
               sim->total_steps(), omp_get_max_threads(), sc.parallel.always ? " (every loop threaded)" : "");
  if (sim->has_fluid())
    std::fprintf(stderr, "  fluid: %zu cells, dx = %g m, dt = %g s, %.1f MB; %s\n", sim->cells(), uc.dx(), uc.dt(),
                 sim->memory_bytes() / 1e6, sim->stability().summary().c_str());
  if (sim->has_fluid()) std::fprintf(stderr, "  relaxation: %s\n", sim->relaxation().c_str());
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
    for (const char* ax : {"x", "y", "z"})
      cols.push_back({"force_" + w + "_" + ax, "N", "fluid force on wall " + w + " (mean over the record interval)"});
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
    if (sim->has_fluid()) cols.push_back({"water_volume", "m^3", "water in the liquid: the lattice liquid less the solids in it"});
    for (const auto& w : sim->solid_wall_names())
      for (const char* ax : {"x", "y", "z"}) cols.push_back({"solid_force_" + w + "_" + ax, "N", "particle contact force on wall " + w});
  }
  // [[probe]]: columns of the series at every record; probes.h5/.csv on their own clock (apps/frame_export/probe_log.hpp)
  for (const auto& c : sim->probe_columns()) cols.push_back({c.name, c.unit, c.description});
  const std::string series_path = out + "/series.h5";
  int status = 0;
  try {
    io::TimeSeriesWriter series(series_path, cols, {{"scene", sc.name}, {"scene_file", scene_path}});
    std::vector<std::string> names;
    for (const auto& c : cols) names.push_back(c.name);
    const bool resumed = !run.columns.empty();
    if (resumed && names != run.columns) throw io::IoError(series_path + ": the checkpoint's series has other columns than this build writes");
    run.columns = names;
    coupling::ProbeLog probes(out, *sim, sc.output.probe_interval, run, {{"scene", sc.name}, {"scene_file", scene_path}});
    for (std::size_t k = 0; k < run.rows(); ++k) {  // the series up to the checkpoint, as it was then
      const std::vector<double> row(run.series.begin() + k * names.size(), run.series.begin() + (k + 1) * names.size());
      series.append(row);
    }
    coupling::Progress progress(sim->time(), sc.time.end, sim->has_fluid() ? "MLUPS" : "M particle-steps/s");
    const long every = std::max(1L, long(std::llround(uc.time_to_steps(sc.output.interval))));
    const long steps0 = sim->steps_done();
    const double wall0 = run.wall_time;
    coupling::CheckpointClock clock(sc.checkpoint, run.next_checkpoint, 0.0);
    // scheduled records also go into the checkpointed series; the extra record at a stop does not
    // The fluid loads are means over the record interval, the rate of each wall's impulse since the
    // last scheduled record (a single step's force alternates: coupling::Record::wall_impulses);
    // run.app holds that record's time and impulses (3 per wall) for a resume.
    auto write_record = [&](bool scheduled = true) {
      const auto r = sim->record();
      std::vector<double> row = {r.time, r.kinetic_energy, r.mean_velocity_x, r.max_speed, r.mass_error, wall0 + progress.elapsed()};
      const bool interval = run.app.size() == 1 + 3 * r.wall_impulses.size() && r.time > run.app[0];
      for (std::size_t w = 0; w < r.wall_forces.size(); ++w)
        for (std::size_t d = 0; d < 3; ++d)
          row.push_back(interval ? (r.wall_impulses[w][d] - run.app[1 + 3 * w + d]) / (r.time - run.app[0]) : r.wall_forces[w][d]);
      if (scheduled && sim->has_fluid()) {
        run.app = {r.time};
        for (const auto& i : r.wall_impulses) run.app.insert(run.app.end(), i.begin(), i.end());
      }
      if (sim->has_fluid()) row.insert(row.end(), {r.front_x_liquid, r.tau_capped, r.tau_clamped});
      if (sim->has_particles()) {
        row.insert(row.end(), {r.kinetic_energy_solid, r.particles, r.broken_volume, r.solid_volume, r.front_x});
        if (sim->has_fluid()) row.push_back(r.water_volume);
        for (const auto& f : r.solid_wall_forces) row.insert(row.end(), f.begin(), f.end());
      }
      row.insert(row.end(), r.probes.begin(), r.probes.end());
      series.append(row);
      if (scheduled) run.series.insert(run.series.end(), row.begin(), row.end());
      char extra[128];
      if (sim->has_fluid())
        std::snprintf(extra, sizeof extra, "u_max %.3g m/s | mass err %.1e | tau clamped %.0f", r.max_speed, r.mass_error,
                      r.tau_clamped);
      else
        std::snprintf(extra, sizeof extra, "%.0f particles | front %.3f m | KE %.3g J", r.particles, r.front_x,
                      r.kinetic_energy_solid);
      progress.update(r.time, double(sim->cells()) * double(sim->steps_done() - steps0), extra,
                      sim->steps_done() == sim->total_steps());
    };
    const double frame_dt = sc.particles.frame_interval > 0 ? sc.particles.frame_interval : sc.time.end / 10.0;
    auto write_frame = [&] {
      if (!sim->has_particles() || sim->time() + 1e-12 < run.next_particle_frame) return;
      char name[64];
      std::snprintf(name, sizeof name, "/particles_%04ld.h5", run.particle_frames++);
      frames::write_particle_frame(*sim, out + name);
      if (!sim->has_fluid() && sc.output.frames) {  // ParaView: the particles of a DEM-only run
        std::filesystem::create_directories(out + "/frames");
        frames::write_field_frame(*sim, out + "/frames", run.particle_frames - 1, out + "/frames.xdmf");
      }
      run.next_particle_frame += frame_dt;
    };
    auto write_vdb = [&] {
      if (!sim->has_fluid() || !sc.output.frames || sim->time() + 1e-12 < run.next_vdb_frame) return;
      std::filesystem::create_directories(out + "/frames");
      char name[64];
      std::snprintf(name, sizeof name, "/frames/fluid_%04ld.vdb", run.vdb_frames++);
      frames::write_vdb_frame(*sim, out + name, sc.name, sc.domain.dx);  // fluid grids, and particles as points
      frames::write_field_frame(*sim, out + "/frames", run.vdb_frames - 1, out + "/frames.xdmf");  // the same for ParaView
      run.next_vdb_frame += sc.output.frame_interval;
    };
    bool can_checkpoint = true;  // false once the run's solvers said they cannot be checkpointed
    auto checkpoint = [&]() {  // at the end of a step whose outputs are written
      clock.written(sim->time(), progress.elapsed());
      run.next_checkpoint = clock.next_time();
      run.wall_time = wall0 + progress.elapsed();
      try {
        const auto f = simulate_app::rotate_checkpoint(out, sim->steps_done(), sc.checkpoint.keep, *sim, run);
        std::fprintf(stderr, "simulate: checkpoint %s (%.1f MB in %.2f s)\n", f.path.c_str(), f.megabytes, f.seconds);
      } catch (const coupling::SimulationError& e) {  // the temporary is gone; the run goes on
        std::fprintf(stderr, "simulate: no checkpoint: %s\n", e.what());
        can_checkpoint = false;
      }
      return can_checkpoint;
    };
    try {
      if (!resumed) {
        write_record();
        probes.sample(*sim);
        write_frame();
        write_vdb();
      }
      while (sim->steps_done() < sim->total_steps()) {
        if (g_stop || (stop_at > 0 && sim->time() + 1e-12 >= stop_at)) {  // Ctrl-C / SIGTERM / --stop-at: the step is
          // finished; checkpoint, record it and stop cleanly
          const bool resumable = checkpoint();
          write_record(false);
          progress.finish();
          std::fprintf(stderr,
                       "simulate: stopped (%s) at t = %g s (step %ld of %ld); the outputs so far are complete in %s.\n",
                       g_stop ? (g_stop == SIGINT ? "SIGINT" : "SIGTERM") : "--stop-at", sim->time(), sim->steps_done(),
                       sim->total_steps(), out.c_str());
          if (resumable) std::fprintf(stderr, "  resume with: simulate --resume %s\n", out.c_str());
          else std::fprintf(stderr, "  no checkpoint was written: this run cannot be resumed\n");
          status = 130;
          break;
        }
        sim->step();
        if (sim->steps_done() % every == 0 || sim->steps_done() == sim->total_steps()) write_record();
        probes.after_step(*sim);
        write_frame();
        write_vdb();
        if (sc.checkpoint.enabled() && can_checkpoint && sim->steps_done() < sim->total_steps() &&
            clock.due(sim->time(), progress.elapsed()))
          checkpoint();
      }
    } catch (const coupling::WatchdogError& e) {
      progress.finish();
      std::fprintf(stderr, "simulate: run stopped: %s\n  the series up to here is in %s\n", e.what(), series_path.c_str());
      status = 3;
      char name[64];  // the state at the trip, for inspection (not in the resume rotation)
      std::snprintf(name, sizeof name, "/diagnostic_step_%ld.h5", sim->steps_done());
      try {
        const auto f = simulate_app::write_run_checkpoint(out + name, *sim, run);
        std::fprintf(stderr, "  diagnostic checkpoint (state at the trip): %s (%.1f MB)\n", f.path.c_str(), f.megabytes);
      } catch (const std::exception& d) {
        std::fprintf(stderr, "  no diagnostic checkpoint: %s\n", d.what());
      }
    }
    progress.finish();
    series.close();
    probes.close();
    if (status == 0 && sc.output.profile && sim->has_fluid()) {
      const auto p = sim->profile();
      io::write_arrays_atomically(out + "/profile.h5", {{"z", "m", p.z}, {"u_x", "m/s", p.u_x}},
                                  {{"scene", sc.name}, {"time", std::to_string(sim->time())}});
    }
    io::write_text_atomically(out + "/scene.toml", run.scene_text);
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
