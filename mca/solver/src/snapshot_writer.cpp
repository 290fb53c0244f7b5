#include "cermet/mca/snapshot_writer.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mca/state_stream.hpp"
#include "cermet/mixture/stress_measures.hpp"

namespace cermet::mca {

SnapshotWriter::SnapshotWriter(std::filesystem::path h5) : h5_(std::move(h5)), file_(h5_) {}

void SnapshotWriter::write(const Solver& solver, const std::string& label,
                           const SnapshotClock& clock) {
  const Model& m = solver.model();
  const auto& a = m.automata;
  const std::size_t n = a.size();
  char name[64];
  std::snprintf(name, sizeof name, "snapshot_%04d", int(entries_.size()));
  group(name);
  const std::string g = std::string(name) + "/";
  // One point set of n automata with `components` values each.
  const auto write_points = [&](const char* field, const auto& values, std::size_t count,
                                std::uint64_t components = 1) {
    std::vector<std::uint64_t> dims = {count};
    if (components > 1) dims.push_back(components);
    put(g + field, values, dims);
  };
  std::vector<double> xyz(3 * n), vel(3 * n), stress(9 * n), s_int(n), s_mean(n);
  // The lattice site of each automaton (its reference position) beside the current one, so that a
  // field can be compared with a continuum one without rebuilding the lattice.
  std::vector<double> ref_xyz(3 * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    ref_xyz[3 * i] = a.ref_x[i];
    ref_xyz[3 * i + 1] = a.ref_y[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    xyz[3 * i] = a.ref_x[i] + a.ux[i];
    xyz[3 * i + 1] = a.ref_y[i] + a.uy[i];
    xyz[3 * i + 2] = 0.0;
    vel[3 * i] = a.vx[i];
    vel[3 * i + 1] = a.vy[i];
    vel[3 * i + 2] = 0.0;
    const mixture::PlaneStress3 s{a.sxx[i], a.syy[i], a.sxy[i], a.szz[i]};
    const double t[9] = {s.xx, s.xy, 0, s.xy, s.yy, 0, 0, 0, s.zz};
    std::copy(t, t + 9, stress.begin() + 9 * i);
    s_int[i] = mixture::stress_intensity(s);
    s_mean[i] = mixture::mean_stress(s);
  }
  write_points("position_m", xyz, n, 3);
  write_points("reference_position_m", ref_xyz, n, 3);
  write_points("velocity_m_per_s", vel, n, 3);
  write_points("stress_Pa", stress, n, 9);
  write_points("stress_intensity_Pa", s_int, n);
  write_points("mean_stress_Pa", s_mean, n);
  write_points("plastic_strain", a.eq_plastic_strain, n);
  write_points("rotation_rad", a.theta, n);
  write_points("tic_fraction", a.tic_fraction, n);
  write_points("material", a.material, n);
  write_points("phase", a.phase, n);
  write_points("particle_id", a.particle, n);
  write_points("broken_bonds", a.broken_bonds, n);
  std::vector<std::uint32_t> ids(n);
  for (std::size_t i = 0; i < n; ++i) ids[i] = std::uint32_t(i);
  write_points("id", ids, n);
  // Crack pattern: where the broken bonds were, in the current configuration (midpoint of the
  // two automata), with the pair type.
  const auto& p = m.pairs;
  std::vector<double> crack_xyz;
  std::vector<std::uint8_t> crack_type;
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (p.state[k] == std::uint8_t(PairState::Linked)) continue;
    const std::uint32_t i = p.i[k], j = p.j[k];
    crack_xyz.push_back(0.5 * (a.ref_x[i] + a.ux[i] + a.ref_x[j] + a.ux[j]));
    crack_xyz.push_back(0.5 * (a.ref_y[i] + a.uy[i] + a.ref_y[j] + a.uy[j]));
    crack_xyz.push_back(0.0);
    crack_type.push_back(p.type[k]);
  }
  const std::size_t nc = crack_type.size();
  write_points("crack_position_m", crack_xyz, nc, 3);
  write_points("crack_pair_type", crack_type, nc);
  put_attribute(name, "time_s", solver.time_s());
  // The time axis's name is in the XDMF (time_axis); its value and the scalars as attributes.
  put_attribute(name, "time_value", clock.value);
  for (const auto& [scalar, value] : clock.scalars)
    if (scalar != "time_s") put_attribute(name, scalar, value);
  flush();
  entries_.push_back({name, label, clock, n, nc});
}

void SnapshotWriter::group(const std::string& path) {
  file_.create_group(path);
  calls_.push_back({Call::Group, path, {}, io::h5::Element::F64, {}, 0.0});
}

void SnapshotWriter::put_attribute(const std::string& object, const std::string& name,
                                   double value) {
  file_.attribute(object, name, value);
  calls_.push_back({Call::Attribute, object, name, io::h5::Element::F64, {}, value});
}

void SnapshotWriter::flush() {
  file_.flush();
  calls_.push_back({Call::Flush, {}, {}, io::h5::Element::F64, {}, 0.0});
}

void SnapshotWriter::Entry::checkpoint_state(StateStream& s) {
  s.io(group);
  s.io(label);
  s.io(clock.axis);
  s.io(clock.value);
  s.io(clock.scalars);
  s.io(automata);
  s.io(cracks);
}

void SnapshotWriter::Call::checkpoint_state(StateStream& s) {
  s.io(kind);
  s.io(path);
  s.io(name);
  s.io(element);
  s.io(dims);
  s.io(value);
}

void SnapshotWriter::checkpoint_state(StateStream& s) {
  s.io(entries_);
  s.io(calls_);
}

void SnapshotWriter::copy_earlier(const std::filesystem::path& earlier) {
  using io::h5::Element;
  const io::h5::Reader in(earlier, "the snapshot file kept in a cermet-mca checkpoint");
  const auto copy = [&](const Call& c, auto element_type) {
    using T = decltype(element_type);
    const std::vector<T> data = in.read<T>(c.path, io::h5::element_count(c.dims));
    if (data.size() != io::h5::element_count(c.dims))
      in.fail(c.path, "dataset of another size than the checkpoint recorded");
    file_.write(c.path, data, c.dims);
  };
  for (const Call& c : calls_) {
    switch (c.kind) {
      case Call::Group:
        file_.create_group(c.path);
        break;
      case Call::Attribute:
        file_.attribute(c.path, c.name, c.value);
        break;
      case Call::Flush:
        file_.flush();
        break;
      case Call::Dataset:
        switch (c.element) {
          case Element::U8:
            copy(c, std::uint8_t{});
            break;
          case Element::U16:
            copy(c, std::uint16_t{});
            break;
          case Element::U32:
            copy(c, std::uint32_t{});
            break;
          case Element::I32:
            copy(c, std::int32_t{});
            break;
          case Element::U64:
            copy(c, std::uint64_t{});
            break;
          case Element::F32:
            copy(c, float{});
            break;
          case Element::F64:
            copy(c, double{});
            break;
        }
        break;
    }
  }
}

void SnapshotWriter::finish(const std::filesystem::path& xdmf) {
  file_.close();
  write_xdmf(xdmf);
}

void SnapshotWriter::write_xdmf(const std::filesystem::path& xdmf) const {
  std::ofstream out(xdmf);
  const std::string h5 = h5_.filename().string();
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n <Domain>\n";
  if (!entries_.empty())
    out << "  <Information Name=\"time_axis\" Value=\"" << entries_.front().clock.axis << "\"/>\n";
  out << "  <Grid Name=\"automata\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  // The snapshot's scalars (exact bending angle, simulated time) as field data of its grid.
  const auto scalars = [&](const Entry& e) {
    char value[32];
    for (const auto& [name, v] : e.clock.scalars) {
      std::snprintf(value, sizeof value, "%.9g", v);
      out << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Grid\">\n"
          << "      <DataItem Dimensions=\"1\" NumberType=\"Float\" Precision=\"8\" "
             "Format=\"XML\">"
          << value << "</DataItem>\n    </Attribute>\n";
    }
  };
  char time_value[32];
  const auto attribute = [&](const Entry& e, const char* name, const char* type, int comps,
                             const char* number, int precision) {
    const char* center = "Node";
    out << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << type << "\" Center=\""
        << center << "\">\n      <DataItem Dimensions=\"" << e.automata;
    if (comps > 1) out << " " << comps;
    out << "\" NumberType=\"" << number << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
        << h5 << ":/" << e.group << "/" << name << "</DataItem>\n"
        << "    </Attribute>\n";
  };
  for (const auto& e : entries_) {
    std::snprintf(time_value, sizeof time_value, "%.9g", e.clock.value);
    out << "   <Grid Name=\"" << e.group << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << time_value << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.automata
        << "\" NodesPerElement=\"1\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n      <DataItem Dimensions=\"" << e.automata
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << e.group
        << "/position_m</DataItem>\n    </Geometry>\n";
    attribute(e, "reference_position_m", "Vector", 3, "Float", 8);
    attribute(e, "id", "Scalar", 1, "UInt", 4);
    attribute(e, "velocity_m_per_s", "Vector", 3, "Float", 8);
    attribute(e, "stress_Pa", "Tensor", 9, "Float", 8);
    attribute(e, "stress_intensity_Pa", "Scalar", 1, "Float", 8);
    attribute(e, "mean_stress_Pa", "Scalar", 1, "Float", 8);
    attribute(e, "plastic_strain", "Scalar", 1, "Float", 8);
    attribute(e, "rotation_rad", "Scalar", 1, "Float", 8);
    attribute(e, "tic_fraction", "Scalar", 1, "Float", 4);
    attribute(e, "material", "Scalar", 1, "UInt", 2);
    attribute(e, "phase", "Scalar", 1, "UChar", 1);
    attribute(e, "particle_id", "Scalar", 1, "Int", 4);
    attribute(e, "broken_bonds", "Scalar", 1, "UInt", 2);
    scalars(e);
    out << "   </Grid>\n";
  }
  out << "  </Grid>\n";
  // The crack pattern as its own temporal collection.
  out << "  <Grid Name=\"cracks\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries_) {
    if (e.cracks == 0) continue;
    std::snprintf(time_value, sizeof time_value, "%.9g", e.clock.value);
    out << "   <Grid Name=\"" << e.group << "_cracks\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << time_value << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.cracks
        << "\" NodesPerElement=\"1\"/>\n"
        << "    <Geometry GeometryType=\"XYZ\">\n      <DataItem Dimensions=\"" << e.cracks
        << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << e.group
        << "/crack_position_m</DataItem>\n    </Geometry>\n"
        << "    <Attribute Name=\"crack_pair_type\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "      <DataItem Dimensions=\"" << e.cracks
        << "\" NumberType=\"UChar\" Precision=\"1\" Format=\"HDF\">" << h5 << ":/" << e.group
        << "/crack_pair_type</DataItem>\n    </Attribute>\n   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  io::check_written(out, xdmf);
}

}  // namespace cermet::mca
