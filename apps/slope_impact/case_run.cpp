#include "case_run.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "apps/frame_export/frame_export.hpp"
#include "coupling/progress.hpp"
#include "coupling/checkpoint.hpp"
#include "apps/frame_export/probe_log.hpp"
#include "io/checkpoint.hpp"
#include "io/time_series.hpp"

namespace slope {

namespace {

std::string checkpoint_dir(const std::string& out) { return out + "/checkpoints"; }

int find(const std::vector<std::string>& names, const std::string& n) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == n) return int(i);
  return -1;
}

}  // namespace

CaseSeries run_case(const scene::Scene& sc, const std::string& out, const RunOptions& opt) {
  coupling::Simulation sim(sc);
  CaseSeries cs;
  cs.case_label = opt.label;
  cs.barrier_x = sc.channel.enabled ? sc.channel.barrier_x : sc.domain.size[0];
  for (const auto& o : sc.domain.obstacles)
    if (o.name == "barrier") cs.barrier_x = o.min[0];
  cs.gauge_x = cs.barrier_x - 0.2;  // DESIGN 10: a gauge 0.1-0.3 m upstream of the barrier
  cs.width = sc.domain.size[1];
  cs.slope_rad = sc.domain.slope_deg * M_PI / 180.0;
  cs.gravity = sc.domain.gravity;
  // Bulk density of the released mixture: particles + the water of the liquid boxes around them.
  double v_box = 0.0, m_solid = 0.0, v_solid = 0.0;
  for (const auto& b : sc.fluid.liquid) v_box += (b[1][0] - b[0][0]) * (b[1][1] - b[0][1]) * (b[1][2] - b[0][2]);
  if (const auto* d = sim.dem_system())
    for (std::size_t i = 0; i < d->particles().size(); ++i) {
      m_solid += d->particles().mass[i];
      v_solid += d->particles().volume(i);
    }
  if (!sim.has_fluid()) v_box = 0.0;
  cs.water_volume = std::max(0.0, v_box - v_solid);
  if (sim.has_fluid() && sc.channel.enabled)
    cs.pore_water = std::max(0.0, sc.channel.release_length * sc.domain.size[1] * sc.channel.release_height - v_solid);
  const double v_mix = std::max(v_box, v_solid / 0.6);  // dry: the bulk volume at a packing of 0.6
  cs.bulk_density = (m_solid + sc.fluid.density * cs.water_volume) / v_mix;

  const int wf = find(sim.wall_names(), "barrier"), ws = find(sim.solid_wall_names(), "barrier");
  if (wf >= 0) sim.track_wall_impulse({"barrier"});  // the only fluid load the case records
  const double n0 = sim.dem_system() ? double(sim.dem_system()->particles().size()) : 0.0;
  std::fprintf(stderr, "slope_impact: %s: %ld fluid steps, threads: %d", opt.label.c_str(), sim.total_steps(), omp_get_max_threads());
  if (sim.has_fluid())
    std::fprintf(stderr, ", dx = %g m, dt = %g s, %s", sim.units().dx(), sim.units().dt(), sim.stability().summary().c_str());
  if (sim.has_fluid()) std::fprintf(stderr, "\n  relaxation: %s", sim.relaxation().c_str());
  if (sim.has_particles()) std::fprintf(stderr, "\n  particles: %s; DEM dt <= %g s", sim.packing_report().c_str(), sim.dem_dt());
  std::fprintf(stderr, "\n");

  std::vector<io::TimeSeriesWriter::Column> cols = {
      {"time", "s", "simulated time"},
      {"force_fluid", "N", "fluid force on the barrier, normal to it (momentum exchange, mean over the record interval)"},
      {"force_solid", "N", "particle contact force on the barrier, normal to it (mean over the record interval)"},
      {"force_total", "N", "force_fluid + force_solid"},
      {"front", "m", "mixture front: the farther of the liquid and the granular front"},
      {"front_liquid", "m", "farthest cell centre with fill >= 1/2"},
      {"front_granular", "m", "largest particle x"},
      {"front_bulk", "m", "front of the bulk: 90th percentile of particle x (the liquid front without particles)"},
      {"depth_gauge", "m", "mixture flow depth at the gauge"},
      {"depth_liquid_gauge", "m", "liquid depth at the gauge"},
      {"depth_granular_gauge", "m", "granular depth at the gauge (90th percentile of sphere tops)"},
      {"particles", "1", "particles present"},
      {"broken", "1", "particles broken so far"},
      {"broken_volume", "m^3", "volume of the broken particles"},
      {"solid_volume", "m^3", "volume of the particles present"},
      {"fines_volume", "m^3", "fines carried by the fluid"},
      {"fines_mean_v", "1", "mean fines fraction v over the cells holding fines"},
      {"fines_mean_yield", "Pa", "mean yield stress over the cells holding fines (0 unless the law takes it per cell)"},
      {"unyielded_cells", "1", "liquid/interface cells at the viscosity cap (below the yield stress) in the last step"},
      {"mass_error", "1", "relative change of the fluid's conserved quantity (with displacement: the water less the broken volume)"},
      {"water_volume", "m^3", "water in the liquid: the lattice liquid less the solids in it (coupling/water_volume.hpp)"},
      {"kinetic_energy_fluid", "J", "kinetic energy of the liquid"},
      {"kinetic_energy_solid", "J", "kinetic energy of the particles"},
      {"max_speed", "m/s", "largest speed of a liquid/interface cell"},
      {"max_speed_x", "m", "x of that cell's centre (channel frame)"},
      {"max_speed_z", "m", "z of that cell's centre (normal to the bed)"},
      {"max_speed_fill", "1", "fill of that cell (1 liquid, below 1 interface)"},
      {"speed_limited_cells", "1", "interface cells brought down to free_surface.interface_max_speed since the start"},
      {"wall_time", "s", "wall-clock time since the start"}};
  // the scene's [[probe]] gauges: series columns at every record, probes.h5/.csv on their own clock
  for (const auto& c : sim.probe_columns()) cols.push_back({c.name, c.unit, c.description});
  std::vector<std::string> names;
  for (const auto& c : cols) names.push_back(c.name);
  coupling::RunState run;  // what a checkpoint holds besides the solvers (coupling/checkpoint.hpp)
  std::string resumed_from;
  if (opt.resume) {
    resumed_from = io::latest_checkpoint(checkpoint_dir(out));
    io::CheckpointReader in(resumed_from);
    run = coupling::read_run(in);
    if (run.scene_text != opt.command)
      throw coupling::SimulationError(resumed_from + ": written by another command:\n  " + run.scene_text +
                                      "\nresume with that one (slope_impact --resume DIR reads it from DIR/command.txt)");
    if (run.columns != names) throw io::IoError(resumed_from + ": the checkpoint's series has other columns than this build writes");
    coupling::restore_run(in, sim);
    std::fprintf(stderr, "slope_impact: %s: resuming from %s (t = %g s, step %ld)\n", opt.label.c_str(), resumed_from.c_str(),
                 sim.time(), sim.steps_done());
  } else {
    run.scene_text = opt.command;
    run.scene_file = sc.file;
    run.columns = names;
  }
  io::TimeSeriesWriter series(out + "/series.h5", cols, {{"scene", sc.name}, {"case", opt.label}});
  coupling::ProbeLog probes(out, sim, sc.output.probe_interval, run, {{"scene", sc.name}, {"case", opt.label}});
  coupling::Progress progress(sim.time(), sc.time.end, sim.has_fluid() ? "MLUPS" : "M particle-steps/s");
  const long steps0 = sim.steps_done();
  const double wall0 = run.wall_time;
  const double dt = sim.has_fluid() ? sim.units().dt() : sim.dem_dt();
  const long every = std::max(1L, long(std::llround(sc.output.interval / dt)));
  const long frame_every = std::max(1L, long(std::llround(sc.output.frame_interval / dt)));
  double last_t = 0.0, last_impulse = 0.0;
  long frames = run.vdb_frames;
  std::filesystem::create_directories(out + "/frames");
  // The case's series from a row of the file (the record's, or one replayed from a checkpoint).
  const int i_broken = find(names, "broken"), i_mass = find(names, "mass_error");
  std::vector<std::vector<double>*> kept = {&cs.t, &cs.f_fluid, &cs.f_solid, &cs.f_total, &cs.front, &cs.front_liquid,
                                            &cs.front_granular, &cs.front_bulk, &cs.depth, &cs.depth_liquid, &cs.depth_granular,
                                            &cs.particles, &cs.broken, &cs.broken_volume, &cs.solid_volume, &cs.fines_volume,
                                            &cs.fines_mean_v};  // columns 0..16, in order
  auto keep = [&](const std::vector<double>& row) {
    for (std::size_t k = 0; k < kept.size(); ++k) kept[k]->push_back(row[k]);
    cs.mass_error.push_back(row[std::size_t(i_mass)]);
    (void)i_broken;
  };
  for (std::size_t k = 0; k < run.rows(); ++k) {  // a resumed run: the series up to the checkpoint, as it was
    const std::vector<double> row(run.series.begin() + long(k * names.size()), run.series.begin() + long((k + 1) * names.size()));
    series.append(row);
    keep(row);
  }
  // the last record's time and barrier impulses, solid and fluid: each load is the mean over the
  // record interval, the impulse's rate (a single fluid step's force alternates: Record::wall_impulses)
  double last_fluid_impulse = 0.0;
  if (opt.resume && run.app.size() == 3) {
    last_t = run.app[0];
    last_impulse = run.app[1];
    last_fluid_impulse = run.app[2];
  }
  auto record = [&] {
    const auto r = sim.record();
    double ff = wf >= 0 ? r.wall_forces[std::size_t(wf)][0] : 0.0;  // the first record: this step's
    if (wf >= 0 && r.time > last_t) {
      const double imp = r.wall_impulses[std::size_t(wf)][0];
      ff = (imp - last_fluid_impulse) / (r.time - last_t);
      last_fluid_impulse = imp;
    }
    double fs = 0.0;
    if (ws >= 0) {
      const double imp = r.solid_wall_impulses[std::size_t(ws)][0];
      fs = r.time > last_t ? (imp - last_impulse) / (r.time - last_t) : 0.0;
      last_impulse = imp;
    }
    last_t = r.time;
    const double x = sc.channel.enabled ? cs.gauge_x : 0.0;
    const auto d = sim.flow_depth(x);
    const double front = std::max(r.front_x_liquid, r.front_x);
    const double front_bulk = n0 > 0 ? r.front_x_bulk : r.front_x_liquid;
    std::vector<double> row = {r.time, ff, fs, ff + fs, front, r.front_x_liquid, r.front_x, front_bulk, d.mixture(), d.liquid,
                                     d.granular, r.particles, n0 - r.particles, r.broken_volume, r.solid_volume,
                                     r.fines_volume, r.fines_mean_v, r.fines_mean_yield, r.tau_capped, r.mass_error, r.water_volume, r.kinetic_energy,
                                     r.kinetic_energy_solid, r.max_speed, r.max_speed_at[0], r.max_speed_at[2],
                                     r.max_speed_fill, r.speed_limited, wall0 + progress.elapsed()};
    row.insert(row.end(), r.probes.begin(), r.probes.end());
    series.append(row);
    run.series.insert(run.series.end(), row.begin(), row.end());
    keep(row);
    char extra[160];
    std::snprintf(extra, sizeof extra, "%.0f particles, %.0f broken | F %.3g kN | front %.2f m | mass err %.1e", r.particles,
                  n0 - r.particles, (ff + fs) / 1e3, front, r.mass_error);
    const double steps = double(sim.steps_done() - steps0);
    const double updates = sim.has_fluid() ? double(sim.cells()) * steps : n0 * steps;
    progress.update(r.time, updates, extra, sim.steps_done() == sim.total_steps());
  };
  auto frame = [&] {
    if (!opt.frames) return;
    char name[64];
    if (sim.has_particles()) {
      std::snprintf(name, sizeof name, "/particles_%04ld.h5", frames);
      frames::write_particle_frame(sim, out + name);
    }
    if (sim.has_fluid() || sim.has_particles()) {
      // fluid_NNNN.vdb holds the fluid grids and the particle point grid; particles_NNNN.vdb a dry scene's points
      std::snprintf(name, sizeof name, sim.has_fluid() ? "/frames/fluid_%04ld.vdb" : "/frames/particles_%04ld.vdb", frames);
      frames::write_vdb_frame(sim, out + name, sc.name, sc.effects.fluid ? sc.domain.dx : 0.01);
      frames::write_field_frame(sim, out + "/frames", frames, out + "/frames.xdmf");  // the same for ParaView
    }
    ++frames;
  };
  coupling::CheckpointClock clock(sc.checkpoint, run.next_checkpoint, 0.0);
  auto checkpoint = [&] {
    clock.written(sim.time(), progress.elapsed());
    run.next_checkpoint = clock.next_time();
    run.vdb_frames = frames;
    run.app = {last_t, last_impulse, last_fluid_impulse};
    run.wall_time = wall0 + progress.elapsed();
    const std::string path = io::checkpoint_file(checkpoint_dir(out), sim.steps_done());
    const double w0 = progress.elapsed();
    io::CheckpointWriter w(path);
    coupling::save_run(w, sim, run);
    w.commit();
    io::prune_checkpoints(checkpoint_dir(out), sc.checkpoint.keep);
    std::fprintf(stderr, "\nslope_impact: checkpoint %s (%.1f MB in %.2f s)\n", path.c_str(), double(w.bytes()) / 1e6,
                 progress.elapsed() - w0);
    return path;
  };
  std::filesystem::create_directories(checkpoint_dir(out));
  if (!opt.resume) {
    record();
    probes.sample(sim);
    frame();
  }
  while (sim.steps_done() < sim.total_steps()) {
    if ((opt.stop && *opt.stop) || (opt.stop_at > 0 && sim.time() + 1e-12 >= opt.stop_at)) {
      const std::string path = checkpoint();
      progress.finish();
      series.close();
      probes.close();
      throw Stopped(opt.label + ": stopped at t = " + std::to_string(sim.time()) + " s (step " + std::to_string(sim.steps_done()) +
                        "); the outputs so far are complete",
                    path);
    }
    sim.step();
    const bool recorded = sim.steps_done() % every == 0 || sim.steps_done() == sim.total_steps();
    if (recorded) record();
    probes.after_step(sim);
    if (sim.steps_done() % frame_every == 0) frame();
    if (recorded && sc.checkpoint.enabled() && sim.steps_done() < sim.total_steps() && clock.due(sim.time(), progress.elapsed()))
      checkpoint();
  }
  progress.finish();
  series.close();
  probes.close();
  cs.wall_time = wall0 + progress.elapsed();
  cs.steps = sim.steps_done();
  cs.stages = sim.stage_times();
  return cs;
}

bool has_checkpoint(const std::string& out_dir) {
  return !io::list_checkpoints(checkpoint_dir(out_dir)).empty();
}

}  // namespace slope
