#include "rockdem/io/run_writer.hpp"
#include "rockdem/io/checkpoint.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <cmath>
#include <fstream>
#include <gsl/gsl_fit.h>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "rockdem/io/case_file.hpp"
#include "rockdem/analysis/curve_analysis.hpp"
#include "rockdem/io/digest.hpp"
#include "rockdem/model/stability.hpp"
#include "rockdem/io/version.hpp"
#include "rockdem/kernel/step_kernel.hpp"

namespace rockdem {

namespace {


// The laboratory's tests but the paper's compression record the lateral strains and stress
bool lateral_columns(const CaseConfig& cfg) { return cfg.loading.test != LabTest::compression; }

// The axial strain of the headline definition
double axial_strain(const Observation& o, const CaseConfig& cfg) {
  return cfg.model.strain_definition == StrainDefinition::wall_gap ? o.strain_wall_gap : o.strain_end_layers;
}

void csv_header(std::ostream& o, const CaseConfig& cfg) {
  o << "# " << provenance_line(cfg) << "\n"
    << "step,time_s,strain_wall_gap,strain_end_layers,stress_top_envelope_pa,"
       "stress_bottom_envelope_pa,stress_top_centres_pa,stress_bottom_centres_pa,intact_bonds,"
       "contacts,kinetic_translation_j,kinetic_rotation_j,elastic_stored_j,wall_work_j,"
       "viscous_dissipated_j,friction_dissipated_j,break_released_j,max_rotation_deg,force_top_n,force_bottom_n"
    << (lateral_columns(cfg) ? ",strain_lateral_x,strain_lateral_y,strain_volumetric,stress_lateral_pa" : "")
    << "\n";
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

// The laboratory's tests (MODEL.md, "The laboratory's tests"): tension's curve is read with
// the signs turned (its peak is the tensile strength); the confined test's from the end of
// the ramp on (its platens' stress is the deviator sigma_axial - p: p acts on the end layers).
Headline headline(const std::vector<CurveRow>& rows, const Simulation& s, StrainDefinition sd,
                  StressArea sa, long first_break_step) {
  std::vector<double> strain, stress;
  const double area = stress_area(s, sa);
  const LabTest test = s.cfg.loading.test;
  const double sign = test == LabTest::tension ? -1.0 : 1.0;
  const long from = s.cfg.loading.ramp_steps();
  for (const CurveRow& r : rows) {
    if (r.step < from) continue;
    strain.push_back(sign * (sd == StrainDefinition::wall_gap ? r.o.strain_wall_gap : r.o.strain_end_layers));
    stress.push_back(sign * r.o.force_top / area);
  }
  Headline h;
  h.f = analyse_curve(strain, stress);
  const double until = h.f.strain_at_drop >= 0.0 ? h.f.strain_at_drop : strain.back();
  const std::size_t skipped = rows.size() - strain.size();
  for (std::size_t k = 0; k < strain.size(); ++k) {
    const CurveRow& r = rows[skipped + k];
    if (strain[k] <= until) h.max_rotation_deg = std::max(h.max_rotation_deg, r.o.max_rotation_deg);
    if (first_break_step >= 0 && h.first_break_strain < 0.0 && r.step >= first_break_step)
      h.first_break_strain = strain[k];
  }
  return h;
}

// Poisson's ratio of the elastic part: minus the least-squares slope of the mean lateral strain
// against the axial one over the rows of the modulus fit (10-50% of the peak, before it), with
// the signs of the headline
double poissons_ratio(const std::vector<CurveRow>& rows, const Simulation& s, const Headline& h) {
  const double area = stress_area(s, s.cfg.model.stress_area);
  const double sign = s.cfg.loading.test == LabTest::tension ? -1.0 : 1.0;
  std::vector<double> axial, lateral;
  for (const CurveRow& r : rows) {
    if (r.step < s.cfg.loading.ramp_steps()) continue;
    const double q = sign * r.o.force_top / area;
    const double e = sign * axial_strain(r.o, s.cfg);
    if (e > h.f.strain_at_peak) break;
    if (q < 0.1 * h.f.peak_stress || q > 0.5 * h.f.peak_stress) continue;
    axial.push_back(e);
    lateral.push_back(sign * 0.5 * (r.o.strain_lateral_x + r.o.strain_lateral_y));
  }
  if (axial.size() < 2) return std::nan("");
  double intercept, slope, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(axial.data(), 1, lateral.data(), 1, axial.size(), &intercept, &slope, &cov00, &cov01, &cov11, &sumsq);
  return -slope;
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
    << format_double(ob.force_top) << ',' << format_double(ob.force_bottom);
  if (lateral_columns(cfg_))  // volumetric: the sum of the three (small strains), compression positive
    curve_->stream() << ',' << format_double(ob.strain_lateral_x) << ',' << format_double(ob.strain_lateral_y)
                     << ',' << format_double(axial_strain(ob, cfg_) + ob.strain_lateral_x + ob.strain_lateral_y)
                     << ',' << format_double(ob.stress_lateral);
  curve_->stream() << '\n';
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
  const char* status = to_string(r.status);
  Json options = Json::object();
  model_options(cfg_, [&](const char* key, auto value) { options[key] = value; });
  options["moment_of_inertia"] = "2/5 m0 r0^2";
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
      {"options", options},
      {"by_definition", by_definition}};
  Json out = j;
  if (cfg_.loading.test != LabTest::compression || cfg_.sample.shape == SampleShape::disc) {
    // the laboratory's numbers (MODEL.md, "The laboratory's tests"), under the headline definitions
    Json lab = {{"test", to_string(cfg_.loading.test)}, {"shape", to_string(cfg_.sample.shape)}};
    if (cfg_.loading.test == LabTest::confined) {
      lab["confining_pressure_pa"] = cfg_.loading.confining_pressure;
      lab["confining_ramp_s"] = cfg_.loading.confining_ramp;
      lab["peak_deviator_pa"] = h.f.peak_stress;
      lab["peak_axial_stress_pa"] = h.f.peak_stress + cfg_.loading.confining_pressure;
    }
    if (cfg_.loading.test == LabTest::tension) lab["tensile_strength_pa"] = h.f.peak_stress;
    if (cfg_.loading.test != LabTest::compression) {
      lab["modulus_pa"] = h.f.youngs_modulus;
      lab["poissons_ratio"] = poissons_ratio(d.rows, s, h);
      lab["poissons_ratio_fit"] = "minus the slope of the mean lateral strain against the axial strain over the modulus fit's rows";
    }
    if (cfg_.sample.shape == SampleShape::disc) {
      const double pi = std::acos(-1.0);
      lab["peak_load_n"] = h.f.peak_stress * stress_area(s, cfg_.model.stress_area);
      lab["brazilian_tensile_strength_pa"] = 2.0 * h.f.peak_stress / pi;
      lab["brazilian_formula"] = "2 P / (pi D t), D t the diametral section of the headline stress area (area_envelope_m2 or area_centres_m2)";
    }
    out["laboratory"] = lab;
  }
  AtomicFile f(dir_ + "/summary.json");
  f.stream() << out.dump(2, ' ', false, Json::error_handler_t::replace) << "\n";
  f.commit();
}

}  // namespace rockdem
