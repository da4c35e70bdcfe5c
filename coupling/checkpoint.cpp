#include "coupling/checkpoint.hpp"

namespace coupling {

void save_run(io::StateWriter& w, const Simulation& sim, const RunState& run) {
  w.write_text("run/scene_text", run.scene_text);
  w.write_text("run/scene_file", run.scene_file);
  std::string cols;
  for (const auto& c : run.columns) cols += c + "\n";
  w.write_text("run/columns", cols);
  w.put("run/series", run.series);
  w.put_value("run/particle_frames", std::int64_t(run.particle_frames));
  w.put_value("run/vdb_frames", std::int64_t(run.vdb_frames));
  w.put_value("run/next_particle_frame", run.next_particle_frame);
  w.put_value("run/next_vdb_frame", run.next_vdb_frame);
  w.put_value("run/next_checkpoint", run.next_checkpoint);
  w.put_value("run/wall_time", run.wall_time);
  if (!run.app.empty()) w.put("run/app", run.app);
  if (!run.probe_series.empty()) w.put("run/probe_series", run.probe_series);
  w.put_value("run/time", sim.time());
  sim.save_state(w);
}

RunState read_run(const io::StateReader& r) {
  RunState run;
  const std::string k = "run/";
  run.scene_text = r.read_text(k + "scene_text");
  run.scene_file = r.read_text(k + "scene_file");
  const std::string cols = r.read_text(k + "columns");
  for (std::size_t a = 0, b; (b = cols.find('\n', a)) != std::string::npos; a = b + 1) run.columns.push_back(cols.substr(a, b - a));
  r.get(k + "series", run.series);
  if (!run.columns.empty() && run.series.size() % run.columns.size() != 0)
    throw io::StateError("checkpoint: the stored series is not a whole number of rows (damaged checkpoint)");
  run.particle_frames = long(r.value<std::int64_t>(k + "particle_frames"));
  run.vdb_frames = long(r.value<std::int64_t>(k + "vdb_frames"));
  run.next_particle_frame = r.value<double>(k + "next_particle_frame");
  run.next_vdb_frame = r.value<double>(k + "next_vdb_frame");
  run.next_checkpoint = r.value<double>(k + "next_checkpoint");
  run.wall_time = r.value<double>(k + "wall_time");
  if (r.has(k + "app")) r.get(k + "app", run.app);
  if (r.has(k + "probe_series")) r.get(k + "probe_series", run.probe_series);
  return run;
}

void restore_run(const io::StateReader& r, Simulation& sim) {
  try {
    sim.restore_state(r);
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {  // StateError, or a DEM/fluid size mismatch
    throw SimulationError(std::string("cannot resume: ") + e.what());
  }
}

}  // namespace coupling
