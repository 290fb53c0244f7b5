#include "sampling.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/hdf5_file.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mixture/interface_gradient.hpp"

namespace cermet::fe {

void complete_intensity(FieldSample& s, const std::array<Mandel4, 2>& grad) {
  s.sigma_int_Pa = stress_intensity(s.stress);
  const double m = mean_stress(s.stress);
  const Mandel4 dev = {s.stress[0] - m, s.stress[1] - m, s.stress[2] - m, s.stress[3]};
  for (int d = 0; d < 2; ++d)
    s.grad_sigma_int_Pa_per_m[d] =
        s.sigma_int_Pa > 0 ? 1.5 * dot(dev, grad[d]) / s.sigma_int_Pa : 0.0;
}

std::vector<Point2> read_points_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  const auto fail = [&](int line, const std::string& what) {
    throw io::InputError(
        io::input_message(file.string() + (line > 0 ? ":" + std::to_string(line) : ""),
                          "fe.sample_points", what, "a CSV with a header naming x_um and y_um"));
  };
  if (!in) fail(0, "cannot read the file");
  std::string line;
  if (!std::getline(in, line)) fail(1, "empty file");
  const auto split = [](const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      const auto b = tok.find_first_not_of(" \t\r");
      const auto e = tok.find_last_not_of(" \t\r");
      out.push_back(b == std::string::npos ? std::string() : tok.substr(b, e - b + 1));
    }
    return out;
  };
  const auto header = split(line);
  const auto col = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int cx = col("x_um"), cy = col("y_um");
  if (cx < 0 || cy < 0) fail(1, "the header has no x_um and y_um columns");
  std::vector<Point2> points;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    const auto f = split(line);
    if (static_cast<int>(f.size()) <= std::max(cx, cy)) fail(line_no, "too few columns");
    char* end = nullptr;
    const double x = std::strtod(f[cx].c_str(), &end);
    if (end == f[cx].c_str() || !std::isfinite(x)) fail(line_no, "x_um is not a number");
    const double y = std::strtod(f[cy].c_str(), &end);
    if (end == f[cy].c_str() || !std::isfinite(y)) fail(line_no, "y_um is not a number");
    points.push_back({x * 1e-6, y * 1e-6});
  }
  return points;
}

std::vector<Point2> RegularGrid::points() const {
  std::vector<Point2> p;
  p.reserve(std::size_t(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      p.push_back({x0_m + (i + 0.5) * spacing_m, y0_m + (j + 0.5) * spacing_m});
  return p;
}

RegularGrid regular_grid(const std::array<double, 4>& d, double spacing) {
  RegularGrid g;
  g.x0_m = d[0];
  g.y0_m = d[1];
  g.spacing_m = spacing;
  g.nx = std::max(1, static_cast<int>(std::floor((d[2] - d[0]) / spacing + 1e-9)));
  g.ny = std::max(1, static_cast<int>(std::floor((d[3] - d[1]) / spacing + 1e-9)));
  return g;
}

mixture::GridField stress_intensity_field(const RegularGrid& g,
                                          const std::vector<FieldSample>& samples,
                                          double resolution_m) {
  mixture::GridField f;
  f.x0_m = g.x0_m;
  f.y0_m = g.y0_m;
  f.spacing_m = g.spacing_m;
  f.nx = g.nx;
  f.ny = g.ny;
  f.resolution_m = resolution_m;
  f.value.resize(samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k)
    f.value[k] =
        samples[k].found ? samples[k].sigma_int_Pa : std::numeric_limits<double>::quiet_NaN();
  return f;
}

nlohmann::json statistics(std::vector<double> v) {
  nlohmann::json j;
  j["count"] = v.size();
  if (v.empty()) return j;
  std::sort(v.begin(), v.end());
  const auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const std::size_t k = static_cast<std::size_t>(pos);
    const double t = pos - static_cast<double>(k);
    return k + 1 < v.size() ? (1 - t) * v[k] + t * v[k + 1] : v[k];
  };
  double sum = 0;
  for (double x : v) sum += x;
  j["mean"] = sum / static_cast<double>(v.size());
  j["median"] = quantile(0.5);
  j["p10"] = quantile(0.1);
  j["p90"] = quantile(0.9);
  j["max"] = v.back();
  return j;
}

namespace {

std::ofstream open_csv(const std::filesystem::path& file) {
  std::ofstream out(file);
  io::check_written(out, file);
  out << std::setprecision(10);
  return out;
}

void write_sample_columns(std::ostream& out, const FieldSample& s) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto v = [&](double x) { return s.found ? x : nan; };
  out << v(s.sigma_int_Pa * 1e-6) << ',' << v(s.grad_sigma_int_Pa_per_m[0] * 1e-12) << ','
      << v(s.grad_sigma_int_Pa_per_m[1] * 1e-12) << ',' << v(s.stress[0] * 1e-6) << ','
      << v(s.stress[1] * 1e-6) << ',' << v(s.stress[2] * 1e-6) << ','
      << v(s.stress[3] / kSqrt2 * 1e-6) << ',' << v(mean_stress(s.stress) * 1e-6) << ','
      << v(s.eq_plastic_strain) << ',' << v(s.displacement_m[0] * 1e6) << ','
      << v(s.displacement_m[1] * 1e6);
}

constexpr const char* kSampleHeader =
    "sigma_int_MPa,dsigma_int_dx_MPa_per_um,dsigma_int_dy_MPa_per_um,sigma_xx_MPa,sigma_yy_MPa,"
    "sigma_zz_MPa,sigma_xy_MPa,sigma_mean_MPa,eq_plastic_strain,ux_um,uy_um";

}  // namespace

void write_samples_csv(const std::filesystem::path& file, const std::vector<FieldSample>& samples) {
  auto out = open_csv(file);
  out << "id,x_um,y_um,found," << kSampleHeader << '\n';
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const auto& s = samples[k];
    out << k << ',' << s.x_m[0] * 1e6 << ',' << s.x_m[1] * 1e6 << ',' << (s.found ? 1 : 0) << ',';
    write_sample_columns(out, s);
    out << '\n';
  }
  io::check_written(out, file);
}

void write_grid_hdf5(const std::filesystem::path& file, const RegularGrid& g,
                     const std::vector<FieldSample>& samples, const TimeLabel& time) {
  io::h5::Writer f(file);
  const std::size_t n = samples.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> names;
  const auto field = [&](const char* name, auto get) {
    std::vector<double> d(n);
    for (std::size_t k = 0; k < n; ++k) d[k] = samples[k].found ? get(samples[k]) : nan;
    f.write(name, d, {std::uint64_t(g.ny), std::uint64_t(g.nx)});
    names.emplace_back(name);
  };
  // SI throughout, as the FE field files and the MCA's snapshots (docs/theory/file-contract.md).
  field("stress_intensity_Pa", [](const FieldSample& s) { return s.sigma_int_Pa; });
  field("dstress_intensity_dx_Pa_per_m",
        [](const FieldSample& s) { return s.grad_sigma_int_Pa_per_m[0]; });
  field("dstress_intensity_dy_Pa_per_m",
        [](const FieldSample& s) { return s.grad_sigma_int_Pa_per_m[1]; });
  field("stress_xx_Pa", [](const FieldSample& s) { return s.stress[0]; });
  field("stress_yy_Pa", [](const FieldSample& s) { return s.stress[1]; });
  field("stress_zz_Pa", [](const FieldSample& s) { return s.stress[2]; });
  field("stress_xy_Pa", [](const FieldSample& s) { return s.stress[3] / kSqrt2; });
  field("mean_stress_Pa", [](const FieldSample& s) { return mean_stress(s.stress); });
  field("plastic_strain", [](const FieldSample& s) { return s.eq_plastic_strain; });
  field("ux_m", [](const FieldSample& s) { return s.displacement_m[0]; });
  field("uy_m", [](const FieldSample& s) { return s.displacement_m[1]; });
  std::vector<double> x(std::size_t(g.nx)), y(std::size_t(g.ny));
  for (int i = 0; i < g.nx; ++i) x[std::size_t(i)] = g.x0_m + (i + 0.5) * g.spacing_m;
  for (int j = 0; j < g.ny; ++j) y[std::size_t(j)] = g.y0_m + (j + 0.5) * g.spacing_m;
  f.write("x_m", x, {std::uint64_t(g.nx)});
  f.write("y_m", y, {std::uint64_t(g.ny)});
  f.attribute("/", "origin_x_m", g.x0_m);
  f.attribute("/", "origin_y_m", g.y0_m);
  f.attribute("/", "spacing_m", g.spacing_m);
  f.attribute("/", "layout",
              std::string("(ny, nx), row 0 at y = origin_y_m; sample (j, i) at "
                          "(x_m[i], y_m[j]) = origin + (i + 0.5, j + 0.5) * spacing"));
  f.attribute("/", "time_axis", time.axis);
  f.attribute("/", "time_value", time.value);
  f.attribute("/", "source", std::string("cermet-fe"));
  f.close();

  // The XDMF: a co-rectilinear mesh one node thick whose nodes are the samples. XDMF orders the
  // extents and the origin/spacing slowest first (z, y, x); ParaView's reader lays a
  // 2DCoRectMesh in the y–z plane, hence the 3D mesh with one layer.
  std::filesystem::path xdmf = file;
  xdmf.replace_extension(".xdmf");
  std::ofstream out(xdmf);
  const std::string h5 = file.filename().string();
  char buf[256];
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n <Domain>\n"
      << "  <Information Name=\"time_axis\" Value=\"" << time.axis << "\"/>\n"
      << "  <Grid Name=\"grid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n"
      << "   <Grid Name=\"samples\" GridType=\"Uniform\">\n";
  std::snprintf(buf, sizeof buf, "%.9g", time.value);
  out << "    <Time Value=\"" << buf << "\"/>\n"
      << "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 " << g.ny << " " << g.nx
      << "\"/>\n    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
  std::snprintf(buf, sizeof buf, "0 %.12g %.12g", g.y0_m + 0.5 * g.spacing_m,
                g.x0_m + 0.5 * g.spacing_m);
  out << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">"
      << buf << "</DataItem>\n";
  std::snprintf(buf, sizeof buf, "%.12g %.12g %.12g", g.spacing_m, g.spacing_m, g.spacing_m);
  out << "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">"
      << buf << "</DataItem>\n    </Geometry>\n";
  for (const auto& name : names)
    out << "    <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "     <DataItem Dimensions=\"1 " << g.ny << " " << g.nx
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << h5 << ":/" << name
        << "</DataItem>\n    </Attribute>\n";
  out << "   </Grid>\n  </Grid>\n </Domain>\n</Xdmf>\n";
  io::check_written(out, xdmf);
}

nlohmann::json to_json(const FieldSample& s) {
  return {{"x_um", s.x_m[0] * 1e6},
          {"y_um", s.x_m[1] * 1e6},
          {"found", s.found},
          {"sigma_int_MPa", s.sigma_int_Pa * 1e-6},
          {"grad_sigma_int_MPa_per_um",
           {s.grad_sigma_int_Pa_per_m[0] * 1e-12, s.grad_sigma_int_Pa_per_m[1] * 1e-12}},
          {"sigma_xx_MPa", s.stress[0] * 1e-6},
          {"sigma_yy_MPa", s.stress[1] * 1e-6},
          {"sigma_zz_MPa", s.stress[2] * 1e-6},
          {"sigma_xy_MPa", s.stress[3] / kSqrt2 * 1e-6},
          {"eq_plastic_strain", s.eq_plastic_strain},
          {"displacement_um", {s.displacement_m[0] * 1e6, s.displacement_m[1] * 1e6}}};
}

}  // namespace cermet::fe
