#include "rockdem/io/output.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <type_traits>

#include "rockdem/analysis/clusters.hpp"
#include "rockdem/io/version.hpp"

namespace rockdem {

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)), tmp_(path_ + ".part") {
  out_.open(tmp_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error(tmp_ + ": cannot write (" + std::strerror(errno) + ")");
}
AtomicFile::AtomicFile(std::string path, std::uint64_t keep_bytes)
    : path_(std::move(path)), tmp_(path_ + ".part") {
  std::error_code ec;
  if (!std::filesystem::exists(tmp_, ec)) std::filesystem::rename(path_, tmp_, ec);
  if (ec || std::filesystem::file_size(tmp_, ec) < keep_bytes)
    throw std::runtime_error(tmp_ + ": missing or shorter than the checkpoint says");
  std::filesystem::resize_file(tmp_, keep_bytes, ec);
  if (ec) throw std::runtime_error(tmp_ + ": cannot truncate (" + ec.message() + ")");
  out_.open(tmp_, std::ios::binary | std::ios::app);
  if (!out_) throw std::runtime_error(tmp_ + ": cannot write (" + std::strerror(errno) + ")");
}
std::string AtomicFile::continued_from(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path + ".part", ec) ? path + ".part" : path;
}
void AtomicFile::leave_partial() {
  out_.close();
  done_ = true;
}
AtomicFile::~AtomicFile() {
  if (!done_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}
void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error(tmp_ + ": write failed (" + std::strerror(errno) + ")");
  out_.close();
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error(path_ + ": cannot rename into place (" + std::strerror(errno) + ")");
  done_ = true;
}

std::string format_double(double x) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

std::string provenance_line(const CaseConfig& c) {
  std::string line = std::string("rockdem ") + version() + "; case=" + c.name +
                     "; weak_seed=" + std::to_string(c.sample.weak_seed);
  const auto text = [](auto v) {
    if constexpr (std::is_same_v<decltype(v), double>) return format_double(v);
    else return std::string(v);
  };
  model_options(c, [&](const char* key, auto value) { line += std::string("; ") + key + "=" + text(value); });
  return line +
         (c.loading.test == LabTest::compression
              ? std::string()
              : std::string("; test=") + to_string(c.loading.test) +
                    (c.loading.test == LabTest::confined
                         ? "; confining_pressure=" + format_double(c.loading.confining_pressure) +
                               "; confining_ramp=" + format_double(c.loading.confining_ramp)
                         : std::string()));
}

namespace {

std::string name_of(const char* stem, int index, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%04d.%s", stem, index, ext);
  return buf;
}

void vtu_header(std::ostream& o, const CaseConfig& cfg, std::size_t points, std::size_t cells) {
  o << "<?xml version=\"1.0\"?>\n<!-- " << provenance_line(cfg) << " -->\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
    << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << points << "\" NumberOfCells=\"" << cells
    << "\">\n";
}

void vec_array(std::ostream& o, const char* name, const Array<Vec3>& v) {
  o << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& x : v)
    o << format_double(x.x()) << ' ' << format_double(x.y()) << ' ' << format_double(x.z()) << '\n';
  o << "</DataArray>\n";
}

template <class T>
void scalar_array(std::ostream& o, const char* type, const char* name, const std::vector<T>& v) {
  o << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" format=\"ascii\">\n";
  for (const T& x : v) {
    if constexpr (std::is_floating_point<T>::value) o << format_double(x) << '\n';
    else o << x << '\n';
  }
  o << "</DataArray>\n";
}

void cells(std::ostream& o, std::size_t n, int per_cell, int vtk_type) {
  o << "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n * per_cell; ++k) o << k << '\n';
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t k = 1; k <= n; ++k) o << k * per_cell << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < n; ++k) o << vtk_type << '\n';
  o << "</DataArray>\n</Cells>\n";
}

}  // namespace

SnapshotRecord write_snapshot(const std::string& dir, int index, const Simulation& s,
                              const std::vector<long>& break_step) {
  SnapshotRecord rec{s.time(), s.nominal_strain(), name_of("elements", index, "vtu"),
                     name_of("cracks", index, "vtu")};
  const std::size_t n = s.el.size();
  const Pairs& P = s.pairs;
  std::vector<double> fn_sum(n, 0.0), rot_x(n), rot_deg(n);
  for (std::size_t p = 0; p < P.size(); ++p) {
    fn_sum[P.i[p]] += P.fn[p];
    fn_sum[P.j[p]] += P.fn[p];
  }
  for (std::size_t e = 0; e < n; ++e) {
    fn_sum[e] += s.wall_contacts[0].fn[e] + s.wall_contacts[1].fn[e];
    rot_x[e] = s.el.phi[e].x();
    rot_deg[e] = s.el.phi[e].norm() * 180.0 / M_PI;
  }
  const std::vector<int> cluster = bonded_clusters(n, P);
  std::vector<int> cluster_size(n, 0), unit(n);
  for (int c : cluster) ++cluster_size[c];
  for (std::size_t e = 0; e < n; ++e) unit[e] = cluster_size[cluster[e]] > 4 ? cluster[e] : -1;
  // for ParaView's Point Gaussian (scale by radius), selections by id, damage per element
  const std::vector<double> radius(n, s.cfg.material.r0);
  std::vector<int> id(n), broken(n, 0), intact(n, 0);
  for (std::size_t e = 0; e < n; ++e) id[e] = static_cast<int>(e);
  for (std::size_t p = 0; p < P.bonds_initial; ++p) {
    std::vector<int>& count = P.state[p] == PairState::broken ? broken : intact;
    ++count[P.i[p]], ++count[P.j[p]];
  }

  {
    AtomicFile f(dir + "/" + rec.elements_file);
    std::ostream& o = f.stream();
    vtu_header(o, s.cfg, n, n);
    o << "<Points>\n";
    vec_array(o, "position", s.el.u);
    o << "</Points>\n";
    cells(o, n, 1, 1);  // VTK_VERTEX
    o << "<PointData Scalars=\"normal_force_sum\" Vectors=\"rotation\">\n";
    scalar_array(o, "Float64", "normal_force_sum", fn_sum);
    vec_array(o, "rotation", s.el.phi);
    scalar_array(o, "Float64", "rotation_x", rot_x);
    scalar_array(o, "Float64", "rotation_deg", rot_deg);
    vec_array(o, "velocity", s.el.v);
    scalar_array(o, "Int32", "cluster_id", cluster);
    scalar_array(o, "Int32", "unit_id", unit);  // clusters of more than four elements, else -1
    scalar_array(o, "Float64", "radius", radius);
    scalar_array(o, "Int32", "element_id", id);
    scalar_array(o, "Int32", "broken_bonds", broken);  // the element's initial bonds now broken
    scalar_array(o, "Int32", "intact_bonds", intact);  // and those still intact
    o << "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    f.commit();
  }
  {
    Array<Vec3> ends;
    std::vector<long> step_of;
    for (std::size_t p = 0; p < P.bonds_initial; ++p)
      if (P.state[p] == PairState::broken) {
        ends.push_back(s.el.u[P.i[p]]);
        ends.push_back(s.el.u[P.j[p]]);
        step_of.push_back(break_step[p]);
      }
    AtomicFile f(dir + "/" + rec.cracks_file);
    std::ostream& o = f.stream();
    vtu_header(o, s.cfg, ends.size(), step_of.size());
    o << "<Points>\n";
    vec_array(o, "position", ends);
    o << "</Points>\n";
    cells(o, step_of.size(), 2, 3);  // VTK_LINE
    o << "<CellData Scalars=\"break_step\">\n";
    scalar_array(o, "Int64", "break_step", step_of);
    o << "</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    f.commit();
  }
  {
    AtomicFile f(dir + "/" + name_of("pairs", index, "csv"));
    std::ostream& o = f.stream();
    o << "# " << provenance_line(s.cfg) << "\n# step " << s.step << ", strain "
      << format_double(s.nominal_strain()) << "\ni,j,bonded,fn_n,fs_n\n";
    for (std::size_t p = 0; p < P.size(); ++p)
      if (P.state[p] == PairState::bonded || P.fn[p] > 0.0)
        o << P.i[p] << ',' << P.j[p] << ',' << (P.state[p] == PairState::bonded) << ','
          << format_double(P.fn[p]) << ',' << format_double(P.fs[p].norm()) << '\n';
    f.commit();
  }
  return rec;
}

void write_pvd(const std::string& dir, const std::vector<SnapshotRecord>& snaps,
               const CaseConfig& cfg) {
  AtomicFile f(dir + "/snapshots.pvd");
  std::ostream& o = f.stream();
  o << "<?xml version=\"1.0\"?>\n<!-- " << provenance_line(cfg) << " -->\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (const auto& r : snaps) {
    o << "<DataSet timestep=\"" << format_double(r.time) << "\" part=\"0\" file=\""
      << r.elements_file << "\"/>\n";
    o << "<DataSet timestep=\"" << format_double(r.time) << "\" part=\"1\" file=\""
      << r.cracks_file << "\"/>\n";
  }
  o << "</Collection>\n</VTKFile>\n";
  f.commit();
}

}  // namespace rockdem
