// slope_impact: the seed study end to end (docs/slope_impact.md).
//   slope_impact --case N --out DIR      one Table 2 case (N = 1..8) of data/scenes/slope_impact.toml
//   slope_impact --sweep --out DIR       all eight (or --cases 2,6), DIR/case_N/ each + the sweep
//   slope_impact --sweep --realisations 3 --out DIR   an ensemble per case (packing seeds s..s+2),
//                                        DIR/case_N/rK/, means and standard errors (ensemble.hpp);
//                                        --resume continues it, keeping the finished realisations
//   slope_impact --resume DIR            continues an interrupted run (Ctrl-C / SIGTERM / --stop-at write a
//                                        checkpoint; the scene's [checkpoint] interval too) bit for bit
//   slope_impact --scene FILE --out DIR  any channel scene (e.g. dry granular, pure water)
// Options change the scene's resolution and effects: --dx, --end, --young-scale, --grain-scale, --fines,
// --fines-rheology, --fines-interval, --coverage-snap, --drag, --lattice-velocity, --displacement.
// Bad input exits 2 and writes nothing; a tripped watchdog exits 3 (a sweep goes on without that
// realisation, names it in its stopped.txt and exits 3 at the end); an output error exits 4.
#include <CLI/CLI.hpp>

#include "apps/cli_parse.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "case_run.hpp"
#include "case_summary.hpp"
#include "ensemble.hpp"
#include "coupling/fines/yield_correlation.hpp"
#include "dem/packing.hpp"
#include "io/output_dir.hpp"
#include "io/time_series.hpp"

namespace {

struct Overrides {
  double dx = 0, end = 0, young_scale = 0, grain_scale = 0, lattice_velocity = 0;
  double coverage_snap = -1;  // cells; < 0: the scene's
  int fines_interval = 0;
  std::string fines, fines_rheology, displacement, drag;
};

// The scene of one case: the Table 2 counts by case number, and the command-line overrides.
scene::Scene case_scene(scene::Scene s, int case_id, const Overrides& o) {
  if (case_id > 0) {
    if (!s.effects.particles || s.particles.packing != "table2")
      throw scene::SceneError(s.file + ": --case needs a scene with particles and packing = \"table2\"");
    s.particles.table2_case = case_id;
  }
  if (o.dx > 0) {
    if (!s.effects.fluid) throw scene::SceneError("--dx: the scene has no fluid");
    s.domain.dx = o.dx;
  }
  if (o.end > 0) {
    s.time.end = o.end;
    if (s.output.frame_interval > s.time.end) s.output.frame_interval = s.time.end / 10.0;
  }
  if (o.young_scale > 0) {
    if (!s.effects.particles) throw scene::SceneError("--young-scale: the scene has no particles");
    s.particles.young_scale = o.young_scale;
  }
  if (o.grain_scale > 0) {
    if (!s.effects.particles || s.particles.packing != "table2")
      throw scene::SceneError("--grain-scale: needs a scene with particles and packing = \"table2\"");
    s.particles.grain_scale = o.grain_scale;
  }
  if (!o.fines.empty()) {
    if (o.fines != "off" && !(s.effects.breakage && s.effects.fluid && s.effects.particles))
      throw scene::SceneError("--fines " + o.fines + ": needs a scene with fluid, particles and breakage");
    s.effects.fines = o.fines;
    s.coupling.fines = o.fines;
  }
  if (!o.fines_rheology.empty()) {
    if (s.effects.fines == "off") throw scene::SceneError("--fines-rheology " + o.fines_rheology + ": the scene's fines are off");
    s.coupling.fines_rheology = o.fines_rheology;
    if (o.fines_rheology == "viscosity_and_yield" && !(s.coupling.yield_alpha1 > 0.0)) {  // the scene's [fines] defaults
      const std::string file = DEBRIS_SOURCE_DIR "/" + s.coupling.yield_correlation;
      const auto c = coupling::fines::load_yield_correlation(file, s.coupling.yield_sample);
      s.coupling.yield_correlation = file;
      s.coupling.yield_alpha1 = c.alpha1;
      s.coupling.yield_beta1 = c.beta1;
      s.coupling.yield_v_max = c.cv_max;
      if (!(s.coupling.viscosity_cap > 0.0)) s.coupling.viscosity_cap = 100.0 * s.fluid.viscosity;
    }
  }
  if (o.fines_interval > 0) {
    if (s.effects.fines != "transport") throw scene::SceneError("--fines-interval: the scene's fines are not \"transport\"");
    s.coupling.transport_interval = o.fines_interval;
  }
  if (o.coverage_snap >= 0) {
    if (!(s.effects.fluid && s.effects.particles)) throw scene::SceneError("--coverage-snap: the scene couples no particles to a fluid");
    s.coupling.coverage_snap = o.coverage_snap;
  }
  if (!o.drag.empty()) {
    if (!(s.effects.fluid && s.effects.particles)) throw scene::SceneError("--drag: the scene couples no particles to a fluid");
    s.coupling.drag = o.drag;
  }
  if (!o.displacement.empty()) {
    if (!(s.effects.free_surface && s.effects.particles))
      throw scene::SceneError("--displacement: needs a scene with a free surface and particles");
    s.coupling.displacement = o.displacement == "on";
  }
  if (o.lattice_velocity > 0) {
    if (!s.effects.fluid) throw scene::SceneError("--lattice-velocity: the scene has no fluid");
    s.time.lattice_velocity = o.lattice_velocity;
  }
  return s;
}

// What a resumed sweep must share with the one it continues: the scene, the cases, the realisations
// and every option but --resume/--force/--no-plots (the command line, in order).
std::string sweep_settings(const std::string& scene_path, const std::vector<int>& cases, int realisations, int argc, char** argv) {
  std::string s = "scene " + scene_path + "\ncases";
  for (int c : cases) s += " " + std::to_string(c);
  s += "\nrealisations " + std::to_string(realisations) + "\noptions";
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--resume" || a == "--force" || a == "--no-plots") continue;
    if (a == "--stop-at") {
      ++k;
      continue;
    }
    if (a.rfind("--stop-at=", 0) == 0) continue;
    s += " " + a;
  }
  return s + "\n";
}

// The command line of a run, one argument a line (DIR/command.txt): what `--resume DIR` reruns.
std::string command_file(int argc, char** argv) {
  std::string s;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--resume" || a == "--force") continue;
    if (a == "--stop-at") {
      ++k;
      continue;
    }
    if (a.rfind("--stop-at=", 0) == 0) continue;
    s += a + "\n";
  }
  return s;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int sig) { g_stop = sig; }

int run_plots(const std::string& dir, bool sweep) {
  const std::string cmd = "MPLBACKEND=Agg /usr/bin/python3 " DEBRIS_APPS_DIR "/slope_impact/plot_slope_impact.py '" + dir + "'" +
                          (sweep ? " --sweep" : "");
  return std::system(cmd.c_str());
}

}  // namespace

int run_main(int argc, char** argv);

// `slope_impact --resume DIR`: the run in DIR, continued with the command that started it
// (DIR/command.txt). Every other form goes to run_main as given.
int main(int argc, char** argv) {
  std::signal(SIGINT, on_signal);  // from here on a stop request is served at the next step boundary
  std::signal(SIGTERM, on_signal);
  if (argc == 3 && std::string(argv[1]) == "--resume") {
    const std::string dir = argv[2], file = dir + "/command.txt";
    std::ifstream in(file);
    if (!in) {
      std::fprintf(stderr, "slope_impact: error: --resume %s: %s is missing (a directory slope_impact wrote holds it)\n",
                   dir.c_str(), file.c_str());
      return 2;
    }
    std::vector<std::string> args = {argv[0]};
    for (std::string line; std::getline(in, line);)
      if (!line.empty()) args.push_back(line);
    args.push_back("--resume");
    std::vector<char*> av;
    for (auto& a : args) av.push_back(a.data());
    av.push_back(nullptr);
    return run_main(int(args.size()), av.data());
  }
  return run_main(argc, argv);
}

int run_main(int argc, char** argv) {
  CLI::App app{"slope_impact: debris mixture on a 35 degree channel onto a rigid barrier (seed study, Table 2 cases)"};
  std::string scene_path = DEBRIS_SOURCE_DIR "/data/scenes/slope_impact.toml", out, cases_list;
  int case_id = 0;
  bool sweep = false, force = false, no_plots = false, no_frames = false, resume = false;
  int realisations = 0;  // 0: one run per case in DIR/case_N (no rK level)
  double smoothing = 0.1, surge_window = 0.5;
  Overrides ov;
  app.add_option("--scene", scene_path, "scene file (default data/scenes/slope_impact.toml)");
  app.add_option("--case", case_id, "Table 2 case, 1..8")->check(CLI::Range(1, 8));
  app.add_flag("--sweep", sweep, "run the eight cases (or --cases) into DIR/case_N and compare them");
  app.add_option("--cases", cases_list, "cases of the sweep, e.g. 2,6 (default 1,...,8)");
  app.add_option("--realisations", realisations,
                 "sweep: runs per case with packing seeds s, s+1, ..., s+N-1 (s the scene's), in DIR/case_N/rK; "
                 "the sweep summary gives each figure's mean and standard error")
      ->check(CLI::Range(1, 100));
  app.add_flag("--resume", resume,
               "continue the run in --out DIR with the same options: a case from its newest checkpoint (bit for bit); "
               "a sweep keeping the realisations that finished (their summary.csv) and resuming the interrupted one; "
               "starts anew when DIR is new or empty. `slope_impact --resume DIR` alone reads the options from DIR/command.txt");
  double stop_at = 0.0;
  app.add_option("--stop-at", stop_at, "checkpoint and stop at this simulated time [s] (as Ctrl-C does; for tests)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--out", out, "output directory (must not exist or be empty, unless --force)")->required();
  app.add_flag("--force", force, "overwrite a non-empty output directory");
  app.add_option("--dx", ov.dx, "lattice spacing [m] (overrides the scene)")->check(CLI::Range(1e-4, 1.0));
  app.add_option("--end", ov.end, "simulated time [s] (overrides the scene)")->check(CLI::Range(1e-3, 100.0));
  app.add_option("--young-scale", ov.young_scale, "factor on Young's moduli (overrides the scene)")->check(CLI::Range(1e-8, 1.0));
  app.add_option("--grain-scale", ov.grain_scale,
                 "coarse graining k of a Table 2 case: diameters x k, counts / k^3 (overrides the scene)")
      ->check(CLI::Range(1.0, 4.0));
  app.add_option("--fines", ov.fines, "fines mode: off, seed or transport (overrides the scene)")
      ->check(CLI::IsMember({"off", "seed", "transport"}));
  app.add_option("--fines-rheology", ov.fines_rheology,
                 "what the fines change: viscosity (Eq. 3 only) or viscosity_and_yield (Eq. 3 and a yield stress, docs/fines.md)")
      ->check(CLI::IsMember({"viscosity", "viscosity_and_yield"}));
  app.add_option("--fines-interval", ov.fines_interval,
                 "fluid steps per fines transport step (1: every step, the exact path; docs/fines.md)")
      ->check(CLI::Range(1, 16));
  app.add_option("--coverage-snap", ov.coverage_snap,
                 "sphere centres rounded to multiples of this [cells] for the PSM overlaps, reused while they stay "
                 "(0: the exact path; docs/psm.md)")
      ->check(CLI::Range(0.0, 0.5));
  app.add_option("--drag", ov.drag,
                 "resolved: the partially saturated cells' own drag (B = E); di_felice: Di Felice's drag for the spheres "
                 "below coupling.resolved_diameter cells (docs/psm.md, \"unresolved spheres\")")
      ->check(CLI::IsMember({"resolved", "di_felice"}));
  app.add_option("--lattice-velocity", ov.lattice_velocity,
                 "lattice velocity at time.max_velocity, which sets dt (overrides the scene)")
      ->check(CLI::Range(0.01, 0.3));
  app.add_option("--displacement", ov.displacement,
                 "on: the particles displace the water (the scene's default); off: the lattice liquid keeps its mass and "
                 "the particles are porous to the surface (coupling/water_volume.hpp)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--smoothing", smoothing, "width of the centred moving average of the forces [s]")->check(CLI::Range(0.0, 10.0));
  app.add_option("--surge-window", surge_window,
                 "the front's surge: the largest load within this many seconds of its arrival at the barrier, the P_max "
                 "of Eq. 5 (default 0.5)")
      ->check(CLI::Range(0.01, 100.0));
  app.add_flag("--no-frames", no_frames, "skip particle and OpenVDB frames");
  app.add_flag("--no-plots", no_plots, "skip the PNG plots");
  if (const int rc = apps::parse_command_line(app, argc, argv); rc >= 0) return rc;
  if (sweep && case_id > 0) {
    std::fprintf(stderr, "slope_impact: error: give --case N or --sweep, not both\n");
    return 2;
  }
  if (!sweep && realisations > 0) {
    std::fprintf(stderr, "slope_impact: error: --realisations is an option of --sweep (one case: --sweep --cases N)\n");
    return 2;
  }
  if (resume && force) {
    std::fprintf(stderr, "slope_impact: error: give --resume (keep the finished realisations) or --force (start anew), not both\n");
    return 2;
  }
  std::vector<int> cases;
  if (sweep) {
    if (cases_list.empty()) cases = {1, 2, 3, 4, 5, 6, 7, 8};
    std::stringstream ss(cases_list);
    for (std::string tok; std::getline(ss, tok, ',');) {
      char* end = nullptr;
      const long v = std::strtol(tok.c_str(), &end, 10);
      if (tok.empty() || *end != '\0' || v < 1 || v > 8) {
        std::fprintf(stderr, "slope_impact: error: --cases '%s': '%s' is not a case number 1..8\n", cases_list.c_str(), tok.c_str());
        return 2;
      }
      cases.push_back(int(v));
    }
  } else {
    cases = {case_id};  // 0: the scene's own
  }
  struct Job {
    scene::Scene scene;
    int index;  // realisation 1..N (0: no ensemble level)
    std::string dir;
    int id = 0;  // Table 2 case (0: the scene's own)
  };
  std::vector<Job> jobs;
  try {
    const scene::Scene base = scene::load_scene(scene_path);
    for (int c : cases)
      for (int r = 1; r <= std::max(1, realisations); ++r) {
        Job j{case_scene(base, c, ov), realisations > 0 ? r : 0, out};
        if (j.index > 0) {
          if (!j.scene.effects.particles)
            throw scene::SceneError(scene_path + ": --realisations varies the packing seed; the scene has no particles");
          j.scene.particles.seed += std::uint64_t(r - 1);
        }
        j.id = j.scene.effects.particles && j.scene.particles.packing == "table2" ? j.scene.particles.table2_case : 0;
        if (sweep) j.dir += "/case_" + std::to_string(j.id);
        if (j.index > 0) j.dir += "/r" + std::to_string(r);
        jobs.push_back(std::move(j));
      }
    const bool started = std::filesystem::exists(out) && !std::filesystem::is_empty(out);
    if (resume && started && !sweep) {  // one case: the same command line as the run it continues
      const std::string file = out + "/command.txt";
      std::ifstream in(file);
      std::stringstream ss;
      ss << in.rdbuf();
      if (!in)
        throw io::IoError(file + ": missing: " + out + " is not empty and holds no slope_impact run to resume");
      if (ss.str() != command_file(argc, argv))
        throw io::IoError(file + ": the run in " + out + " was started with other options:\n" + ss.str() +
                          "resume it with `slope_impact --resume " + out + "`, or start anew with --force");
    } else if (resume && started) {
      const std::string settings = out + "/sweep_settings.txt";
      std::ifstream in(settings);
      std::stringstream ss;
      ss << in.rdbuf();
      if (!in)
        throw io::IoError(settings + ": missing: " + out + " is not empty and holds no sweep to resume (--resume continues a "
                          "sweep this program started there, or starts one in an empty or new directory)");
      if (ss.str() != sweep_settings(scene_path, cases, realisations, argc, argv))
        throw io::IoError(settings + ": the sweep in " + out + " was started with other settings:\n" + ss.str() +
                          "resume it with those, or start anew with --force");
    } else {
      io::prepare_output_dir(out, force);
    }
    if (sweep) io::write_text_atomically(out + "/sweep_settings.txt", sweep_settings(scene_path, cases, realisations, argc, argv));
    io::write_text_atomically(out + "/command.txt", command_file(argc, argv));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slope_impact: error: %s\n", e.what());
    return 2;
  }
  std::vector<slope::Realisation> runs;
  std::vector<std::string> stopped;  // realisations a watchdog stopped (sweeps go on without them)
  for (const auto& job : jobs) {
    const auto& sc = job.scene;
    const int id = job.id;
    const std::string& dir = job.dir;
    const std::string label = id > 0 ? "case " + std::to_string(id) : sc.name;
    const unsigned long long seed = sc.effects.particles ? sc.particles.seed : 0;
    double v_table2 = 0.0;
    if (id > 0) v_table2 = dem::table2_case(id).v_fines;
    try {
      if (resume && std::filesystem::exists(dir + "/summary.csv")) {  // finished before: read back
        runs.push_back({id, job.index, seed, label, slope::read_summary_csv(dir + "/summary.csv")});
        std::fprintf(stderr, "slope_impact: %s%s: finished before, kept (%s)\n", label.c_str(),
                     job.index > 0 ? (", realisation " + std::to_string(job.index)).c_str() : "", dir.c_str());
        continue;
      }
      slope::RunOptions ro;
      ro.frames = !no_frames;
      ro.label = label;
      ro.command = sweep_settings(scene_path, cases, realisations, argc, argv);
      ro.resume = resume && slope::has_checkpoint(dir);  // interrupted: from its newest checkpoint
      ro.stop_at = stop_at;
      ro.stop = &g_stop;
      if (resume && !ro.resume && sweep) std::filesystem::remove_all(dir);  // interrupted before a checkpoint: anew
      std::filesystem::create_directories(dir);
      const auto series = slope::run_case(sc, dir, ro);
      auto sum = slope::summarize(series, id, v_table2, smoothing, surge_window);
      sum.dx = sc.effects.fluid ? sc.domain.dx : 0.0;
      if (sc.effects.particles) {
        sum.young_scale = sc.particles.young_scale;
        sum.grain_scale = sc.particles.packing == "table2" ? sc.particles.grain_scale : 1.0;
      }
      slope::write_summary(dir, sum, series);
      io::write_text_atomically(dir + "/scene_used.txt", "scene " + sc.file + ", " + label + "\n");
      std::filesystem::remove_all(dir + "/checkpoints");  // finished: the summary is the result
      runs.push_back({id, job.index, seed, label, slope::summary_fields(sum)});
      std::fprintf(stderr, "slope_impact: %s: F_total max %.4g N (solid %.4g, fluid %.4g); surge %.4g N at %.3g s, deposit %.4g N "
                   "(fluid %.4g); v = %.3g m/s, h = %.3g m, Fr = %.3g, "
                   "alpha = %.3g (Cui %.3g); bulk: v = %.3g m/s, Fr = %.3g, alpha = %.3g (Cui %.3g); %.0f broken; %.0f s\n",
                   label.c_str(), sum.f_total_max, sum.f_solid_max, sum.f_fluid_max, sum.surge_f.value_or(0.0),
                   sum.surge_t.value_or(0.0), sum.quasi_static_f, sum.quasi_static_ff, sum.v_front.value_or(0.0), sum.h_gauge,
                   sum.froude, sum.alpha, sum.alpha_cui, sum.v_bulk.value_or(0.0), sum.froude_bulk, sum.alpha_bulk,
                   sum.alpha_cui_bulk, sum.broken_final, sum.wall_time);
      if (!no_plots && run_plots(dir, false) != 0) std::fprintf(stderr, "slope_impact: plotting failed (outputs are complete)\n");
    } catch (const slope::Stopped& e) {
      std::fprintf(stderr, "\nslope_impact: %s (%s, checkpoint %s)\n  resume with: slope_impact --resume %s\n", e.what(),
                   g_stop ? (g_stop == SIGINT ? "SIGINT" : "SIGTERM") : "--stop-at", e.checkpoint.c_str(), out.c_str());
      return 130;
    } catch (const coupling::WatchdogError& e) {
      std::fprintf(stderr, "slope_impact: %s stopped: %s\n", label.c_str(), e.what());
      if (!sweep) return 3;
      // A sweep goes on: the realisation is left out of the ensemble, named in DIR/.../stopped.txt and
      // in the exit code (3); --resume runs it again.
      io::write_text_atomically(dir + "/stopped.txt", std::string(e.what()) + "\n");
      stopped.push_back(dir);
    } catch (const io::IoError& e) {
      std::fprintf(stderr, "slope_impact: output error: %s\n", e.what());
      std::fflush(stderr);
      std::_Exit(4);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slope_impact: error: %s\n", e.what());
      return 2;
    }
  }
  if (sweep) {
    try {
      slope::write_ensemble(out, runs);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "slope_impact: output error: %s\n", e.what());
      return 4;
    }
    if (!no_plots && run_plots(out, true) != 0) std::fprintf(stderr, "slope_impact: plotting failed (outputs are complete)\n");
  }
  std::fprintf(stderr, "slope_impact: outputs in %s\n", out.c_str());
  if (!stopped.empty()) {
    std::fprintf(stderr, "slope_impact: %zu realisation(s) stopped by a watchdog and left out of the sweep summary:\n",
                 stopped.size());
    for (const auto& d : stopped) std::fprintf(stderr, "  %s (stopped.txt)\n", d.c_str());
    return 3;
  }
  return 0;
}
