#include "rockdem/io/run.hpp"

#include <omp.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "rockdem/io/checkpoint.hpp"
#include "rockdem/io/output.hpp"
#include "rockdem/io/run_writer.hpp"
#include "rockdem/kernel/simulation.hpp"

namespace rockdem {

namespace {

using Row = CurveRow;

// the energy the sample holds and has lost, J: the left side of the ledger (verification/10)
double held_and_lost(const Row& r) {
  return r.o.kinetic_translation + r.o.kinetic_rotation + r.o.elastic_stored + r.l.viscous +
         r.l.friction + r.l.released;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

// Installs the handlers for the life of a run and puts the previous ones back.
struct StopSignals {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  StopSignals() : old_int(std::signal(SIGINT, on_stop_signal)), old_term(std::signal(SIGTERM, on_stop_signal)) { g_stop = 0; }
  ~StopSignals() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
};


}  // namespace

bool creates_energy(const CurveRow& r) {
  return r.l.wall_work > 0.0 && held_and_lost(r) - r.l.wall_work > r.l.wall_work;
}

// The driver loop: steps, and when to record a row, a snapshot, a checkpoint or a line of
// progress; the files themselves are the RunWriter's.
RunResult run_case(const CaseConfig& cfg, const RunOptions& opt) {
  omp_set_num_threads(std::max(1, opt.threads));
  const StopSignals signals;
  const auto t0 = std::chrono::steady_clock::now();
  RunResult result;
  const std::string& dir = opt.out_dir;
  Simulation s = make_simulation(cfg);
  const long steps = cfg.total_steps();
  DriverState d;
  d.break_step.assign(s.pairs.bonds_initial, -1);
  std::vector<double> targets = cfg.output.snapshot_strains;
  std::sort(targets.begin(), targets.end());
  std::vector<double> broken_targets = cfg.output.snapshot_broken;
  std::sort(broken_targets.begin(), broken_targets.end());
  const std::string checkpoint = dir + "/checkpoint.bin";
  if (opt.resume) {
    read_checkpoint(checkpoint, s, d);
    if (opt.stop_at_step >= 0 && opt.stop_at_step <= s.step)
      throw RunRefused("--stop-at-step " + std::to_string(opt.stop_at_step) +
                       " is not after the checkpoint's step " + std::to_string(s.step));
  }
  RunWriter out(dir, cfg, d, opt.resume);
  const long resumed_at = opt.resume ? s.step : -1;
  bool stop_asked = false;  // by on_row
  auto record = [&]() {
    d.rows.push_back({s.step, observe(s), ledger(s)});
    out.row(s, d.rows.back());
    if (opt.on_row && !opt.on_row(s, d.rows.back())) stop_asked = true;
  };
  // On an I/O error the CSVs' temporaries stay as they are: with the last checkpoint they
  // let a resume continue the run.
  try {
    if (!opt.resume) record();
    auto last_print = t0;
    const long first_step = s.step;
    while (s.step < steps) {
      advance(s);
      if (s.non_finite.found) {
        std::ostringstream m;
        m << "non-finite " << s.non_finite.quantity << " of element " << s.non_finite.element
          << " at step " << s.non_finite.step << " (t = " << format_double(s.time()) << " s)";
        result = {RunStatus::failed_non_finite, m.str()};
        break;
      }
      out.breaks(s, d);
      if (s.step % cfg.output.sample_every == 0 || s.step == steps) {
        record();
        if (opt.energy_watchdog && creates_energy(d.rows.back())) {
          const Row& r = d.rows.back();
          std::ostringstream m;
          m << "energy balance violated at step " << s.step << " (strain "
            << format_double(r.o.strain_wall_gap) << "): kinetic + elastic + dissipated = "
            << format_double(held_and_lost(r)) << " J against wall work "
            << format_double(r.l.wall_work)
            << " J; the model is creating energy (model.rotation_slip or loading.time_step)";
          result = {RunStatus::failed_energy, m.str()};
          out.snapshot(s, d);
          break;
        }
      }
      bool snap = false;
      while (d.next_snap < targets.size() && s.nominal_strain() >= targets[d.next_snap] - 1e-12)
        ++d.next_snap, snap = true;
      while (d.next_broken_snap < broken_targets.size() &&
             static_cast<double>(d.broken) >=
                 broken_targets[d.next_broken_snap] * static_cast<double>(s.pairs.bonds_initial))
        ++d.next_broken_snap, snap = true;
      if (snap) out.snapshot(s, d);
      if (g_stop || stop_asked || s.step == opt.stop_at_step) {
        result = {RunStatus::interrupted, "interrupted at step " + std::to_string(s.step) +
                                              "; continue with: rockdem run --resume " + dir};
        break;
      }
      out.check_written();
      if (s.step % cfg.output.checkpoint_every == 0 && s.step < steps) out.checkpoint(s, d);
      // a line of progress: in a log at every 5% of the steps and at each snapshot, on a
      // terminal at most once a second
      const bool twentieth = s.step * 20 / steps != (s.step - 1) * 20 / steps;
      const bool due = opt.progress == Progress::log ? twentieth || snap
                                                     : opt.progress == Progress::terminal && s.step % 500 == 0;
      const auto now = due ? std::chrono::steady_clock::now() : last_print;
      if (due && (opt.progress == Progress::log || now - last_print > std::chrono::seconds(1))) {
        last_print = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double eta = el / static_cast<double>(s.step - first_step) * static_cast<double>(steps - s.step);
        const Row& r = d.rows.back();
        const double kpa = r.o.force_top / stress_area(s, cfg.model.stress_area) / 1e3;
        if (opt.progress == Progress::terminal)
          std::fprintf(stderr, "\rstrain %.5f  stress %8.1f kPa  broken %6ld  eta %5.0f s   ",
                       r.o.strain_wall_gap, kpa, d.broken, eta);
        else
          std::fprintf(stderr,
                       "rockdem: %s step %ld of %ld (%3ld%%)  strain %.5f  stress %.1f kPa  broken %ld  "
                       "elapsed %.1f s  eta %.1f s%s\n",
                       cfg.name.c_str(), s.step, steps, s.step * 100 / steps, r.o.strain_wall_gap, kpa,
                       d.broken, el, eta,
                       snap ? ("  snapshot " + d.snaps.back().elements_file).c_str() : "");
      }
    }
    if (opt.progress == Progress::terminal) std::fprintf(stderr, "\n");
    if (result.status == RunStatus::interrupted) out.checkpoint(s, d);
    out.commit_csvs();
    if (result.status == RunStatus::failed_non_finite) {
      // the last good state: the latest checkpoint, or the start when there is none yet
      Simulation good = make_simulation(cfg);
      DriverState gd;
      gd.break_step.assign(good.pairs.bonds_initial, -1);
      if (std::ifstream(checkpoint).good()) read_checkpoint(checkpoint, good, gd);
      gd.snaps = d.snaps;
      out.snapshot(good, gd);
      d.snaps = gd.snaps;
      result.message += "; last good state (step " + std::to_string(good.step) + ") written as snapshot " +
                        d.snaps.back().elements_file;
    }
    out.summary(s, d, result, opt, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (result.status == RunStatus::completed) std::remove(checkpoint.c_str());
  } catch (const std::exception& e) {
    out.keep_partial();
    const long at = out.checkpoint_step() >= 0 ? out.checkpoint_step() : resumed_at;
    throw std::runtime_error(std::string(e.what()) +
                             (at >= 0 ? "; the run can continue from its checkpoint at step " +
                                            std::to_string(at) + ": rockdem run --resume " + dir
                                      : "; no checkpoint was written yet: run the case again"));
  }
  return result;
}

}  // namespace rockdem
