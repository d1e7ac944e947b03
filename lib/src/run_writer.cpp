#include "rockdem/io/run_writer.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "rockdem/io/case_file.hpp"
#include "rockdem/analysis/curve_analysis.hpp"
#include "rockdem/io/digest.hpp"
#include "rockdem/kernel/stability.hpp"
#include "rockdem/io/version.hpp"
#include "rockdem/kernel/step_kernel.hpp"

namespace rockdem {

namespace {


void csv_header(std::ostream& o, const CaseConfig& cfg) {
  o << "# " << provenance_line(cfg) << "\n"
    << "step,time_s,strain_wall_gap,strain_end_layers,stress_top_envelope_pa,"
       "stress_bottom_envelope_pa,stress_top_centres_pa,stress_bottom_centres_pa,intact_bonds,"
       "contacts,kinetic_translation_j,kinetic_rotation_j,elastic_stored_j,wall_work_j,"
       "viscous_dissipated_j,friction_dissipated_j,break_released_j,max_rotation_deg,force_top_n,"
       "force_bottom_n\n";
}

// Everything a resume continues must be as the checkpoint left it; checked before a byte of
// the folder changes, so that a refused resume leaves the folder as it was. `hashed` gets
// each CSV's digest of the bytes the checkpoint covers.
void check_resumable(const std::string& dir, const DriverState& d, Digest* hashed[2]) {
  const struct {
    const char* name;
    std::uint64_t bytes, digest;
  } csvs[] = {{"stress_strain.csv", d.curve_bytes, d.curve_digest},
              {"breaks.csv", d.breaks_bytes, d.breaks_digest}};
  for (int k = 0; k < 2; ++k) {
    const auto& c = csvs[k];
    const std::string file = AtomicFile::continued_from(dir + "/" + c.name);
    if (!std::ifstream(file).good())
      throw RunRefused(dir + "/" + c.name + ": missing; the checkpoint continues it from byte " +
                       std::to_string(c.bytes));
    if (!add_file_bytes(file, 0, c.bytes, *hashed[k]))
      throw RunRefused(file + ": shorter than the " + std::to_string(c.bytes) +
                       " bytes the checkpoint says it holds");
    if (hashed[k]->value() != c.digest)
      throw RunRefused(file + ": its first " + std::to_string(c.bytes) +
                       " bytes differ from those the checkpoint recorded (edited, or of another run)");
  }
  for (const SnapshotRecord& r : d.snaps)
    for (const std::string& f : {r.elements_file, r.cracks_file})
      if (!std::ifstream(dir + "/" + f).good())
        throw RunRefused(dir + "/" + f + ": missing; the checkpoint lists it as a snapshot of the run");
}

void check_stream(AtomicFile& f) {
  if (!f.stream()) throw std::runtime_error(f.temp_path() + ": write failed (" + std::strerror(errno) + ")");
}

// The headline numbers of a curve under one strain definition and stress area.
struct Headline {
  CurveFeatures f;
  double max_rotation_deg = 0.0, first_break_strain = -1.0;
};

Headline headline(const std::vector<CurveRow>& rows, const Simulation& s, StrainDefinition sd,
                  StressArea sa, long first_break_step) {
  std::vector<double> strain, stress;
  const double area = stress_area(s, sa);
  for (const CurveRow& r : rows) {
    strain.push_back(sd == StrainDefinition::wall_gap ? r.o.strain_wall_gap : r.o.strain_end_layers);
    stress.push_back(r.o.force_top / area);
  }
  Headline h;
  h.f = analyse_curve(strain, stress);
  const double until = h.f.strain_at_drop >= 0.0 ? h.f.strain_at_drop : strain.back();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (strain[k] <= until) h.max_rotation_deg = std::max(h.max_rotation_deg, rows[k].o.max_rotation_deg);
    if (first_break_step >= 0 && h.first_break_strain < 0.0 && rows[k].step >= first_break_step)
      h.first_break_strain = strain[k];
  }
  return h;
}

}  // namespace

RunWriter::RunWriter(std::string dir, const CaseConfig& cfg, const DriverState& d, bool resume)
    : dir_(std::move(dir)), cfg_(cfg) {
  if (resume) {
    Digest* hashed[2] = {&curve_hashed_.digest, &breaks_hashed_.digest};
    check_resumable(dir_, d, hashed);
    curve_hashed_.bytes = d.curve_bytes;
    breaks_hashed_.bytes = d.breaks_bytes;
    curve_ = std::make_unique<AtomicFile>(dir_ + "/stress_strain.csv", d.curve_bytes);
    breaks_ = std::make_unique<AtomicFile>(dir_ + "/breaks.csv", d.breaks_bytes);
    return;
  }
  AtomicFile f(dir_ + "/case.toml");
  f.stream() << "# as run by " << provenance_line(cfg) << "\n" << case_to_toml(cfg);
  f.commit();
  curve_ = std::make_unique<AtomicFile>(dir_ + "/stress_strain.csv");
  breaks_ = std::make_unique<AtomicFile>(dir_ + "/breaks.csv");
  csv_header(curve_->stream(), cfg);
  breaks_->stream() << "# " << provenance_line(cfg) << "\n"
                    << "step,time_s,strain_wall_gap,strain_end_layers,i,j,x,y,z,fn_n,fs_n,cohesion_n\n";
}

void RunWriter::row(const Reference& ref, const CurveRow& r) {
  const auto& ob = r.o;
  const double ae = ref.area_envelope, ac = ref.area_centres;
  const double t = static_cast<double>(r.step) * cfg_.loading.dt;
  curve_->stream() << r.step << ',' << format_double(t) << ',' << format_double(ob.strain_wall_gap) << ','
    << format_double(ob.strain_end_layers) << ',' << format_double(ob.force_top / ae) << ','
    << format_double(ob.force_bottom / ae) << ',' << format_double(ob.force_top / ac) << ','
    << format_double(ob.force_bottom / ac) << ',' << ob.intact_bonds << ',' << ob.contacts << ','
    << format_double(ob.kinetic_translation) << ',' << format_double(ob.kinetic_rotation) << ','
    << format_double(ob.elastic_stored) << ',' << format_double(r.l.wall_work) << ','
    << format_double(r.l.viscous) << ',' << format_double(r.l.friction) << ','
    << format_double(r.l.released) << ',' << format_double(ob.max_rotation_deg) << ','
    << format_double(ob.force_top) << ',' << format_double(ob.force_bottom) << '\n';
}

void RunWriter::breaks(const std::vector<BreakRecord>& events, const Strains& o, DriverState& d) {
  for (const auto& [b, mid] : events) {
    d.break_step[b.pair] = b.step;
    if (d.first_break < 0) d.first_break = b.step;
    ++d.broken;
    breaks_->stream() << b.step << ',' << format_double(b.step * cfg_.loading.dt) << ','
                      << format_double(o.wall_gap) << ',' << format_double(o.end_layers) << ','
                      << b.i << ',' << b.j << ',' << format_double(mid.x()) << ','
                      << format_double(mid.y()) << ',' << format_double(mid.z()) << ','
                      << format_double(b.fn) << ',' << format_double(b.fs) << ','
                      << format_double(b.cohesion) << '\n';
  }
}

void RunWriter::snapshot(const Simulation& s, DriverState& d) {
  d.snaps.push_back(write_snapshot(dir_, static_cast<int>(d.snaps.size()), s, d.break_step));
  write_pvd(dir_, d.snaps, cfg_);
}

void RunWriter::checkpoint(const Simulation& s, DriverState& d) {
  curve_->stream().flush();
  breaks_->stream().flush();
  check_written();
  d.curve_bytes = static_cast<std::uint64_t>(curve_->stream().tellp());
  d.breaks_bytes = static_cast<std::uint64_t>(breaks_->stream().tellp());
  for (auto [file, h, bytes, digest] :
       {std::tuple{curve_.get(), &curve_hashed_, d.curve_bytes, &d.curve_digest},
        std::tuple{breaks_.get(), &breaks_hashed_, d.breaks_bytes, &d.breaks_digest}}) {
    if (!add_file_bytes(file->temp_path(), h->bytes, bytes, h->digest))
      throw std::runtime_error(file->temp_path() + ": cannot read it back for the checkpoint");
    h->bytes = bytes;
    *digest = h->digest.value();
  }
  write_checkpoint(checkpoint_path(), s, d);
  checkpoint_step_ = s.step;
}

void RunWriter::check_written() {
  check_stream(*curve_);
  check_stream(*breaks_);
}

void RunWriter::commit_csvs() {
  curve_->commit();
  breaks_->commit();
}

void RunWriter::keep_partial() {
  curve_->leave_partial();
  breaks_->leave_partial();
}

void RunWriter::summary(const Simulation& s, const DriverState& d, RunResult& r,
                        const RunOptions& opt, double wall_seconds) {
  const Headline h = headline(d.rows, s, cfg_.model.strain_definition, cfg_.model.stress_area, d.first_break);
  r.steps = s.step;
  r.bonds_broken = d.broken;
  r.bonds_initial = static_cast<long>(s.pairs.bonds_initial);
  r.youngs_modulus = h.f.youngs_modulus;
  r.peak_stress = h.f.peak_stress;
  r.strain_at_peak = h.f.strain_at_peak;
  r.strain_at_drop = h.f.strain_at_drop;
  r.wall_seconds = wall_seconds;

  using Json = nlohmann::ordered_json;  // keys in the order written; NaN and inf as null
  // a strain the curve does not have (no drop, no break yet) is null
  const auto strain_or_null = [](double e) { return e >= 0.0 ? Json(e) : Json(nullptr); };
  const char* status = r.status == RunStatus::completed     ? "completed"
                       : r.status == RunStatus::interrupted ? "interrupted"
                                                            : "failed";
  Json by_definition = Json::object();
  for (StrainDefinition sd : {StrainDefinition::wall_gap, StrainDefinition::end_layers})
    for (StressArea sa : {StressArea::envelope, StressArea::centres}) {
      const Headline hd = headline(d.rows, s, sd, sa, d.first_break);
      by_definition[std::string(to_string(sd)) + "/" + to_string(sa)] = {
          {"youngs_modulus_pa", hd.f.youngs_modulus}, {"peak_stress_pa", hd.f.peak_stress},
          {"strain_at_peak", hd.f.strain_at_peak},    {"strain_at_drop", strain_or_null(hd.f.strain_at_drop)},
          {"first_break_strain", strain_or_null(hd.first_break_strain)}};
    }
  const Json j = {
      {"name", cfg_.name},
      {"status", status},
      {"message", r.message},
      {"version", version()},
      {"elements", s.el.size()},
      {"bonds_initial", s.pairs.bonds_initial},
      {"steps", s.step},
      {"time_step_s", cfg_.loading.dt},
      {"stable_time_step_bound_s",
       opt.stable_time_step_bound > 0.0 ? opt.stable_time_step_bound : stable_time_step(cfg_)},
      {"youngs_modulus_pa", h.f.youngs_modulus},
      {"youngs_modulus_fit", "least squares over pre-peak points with 10-50% of peak stress"},
      {"peak_stress_pa", h.f.peak_stress},
      {"strain_at_peak", h.f.strain_at_peak},
      {"strain_at_drop", strain_or_null(h.f.strain_at_drop)},
      {"first_break_strain", strain_or_null(h.first_break_strain)},
      {"bonds_broken_final", d.broken},
      {"max_rotation_deg", h.max_rotation_deg},
      {"wall_seconds", wall_seconds},
      {"threads", std::max(1, opt.threads)},
      {"processes", std::max(1, opt.processes)},
      {"kernel", kernel_of(s).target},
      {"contact_searches", s.schedule.searches},
      {"seed", cfg_.sample.weak_seed},
      {"weak_fraction", cfg_.sample.weak_fraction},
      {"area_envelope_m2", s.ref.area_envelope},
      {"area_centres_m2", s.ref.area_centres},
      {"gap0_m", s.ref.gap0},
      {"options",
       {{"rotation_slip", to_string(cfg_.model.rotation_slip)},
        {"rotation_constraint", to_string(cfg_.model.rotation_constraint)},
        {"strain_definition", to_string(cfg_.model.strain_definition)},
        {"stress_area", to_string(cfg_.model.stress_area)},
        {"wall_stiffness_factor", cfg_.walls.stiffness_factor},
        {"wall_friction", cfg_.walls.mu},
        {"integrator", "leapfrog"},
        {"moment_of_inertia", "2/5 m0 r0^2"}}},
      {"by_definition", by_definition}};
  AtomicFile f(dir_ + "/summary.json");
  f.stream() << j.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
  f.commit();
}

}  // namespace rockdem
