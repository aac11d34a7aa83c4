// ParaView output: one VTK XML unstructured grid of vertex cells per output time, indexed by a
// .pvd collection.
#include <charconv>
#include <cstdio>
#include <filesystem>

#include "casmf/io/output.hpp"
#include "output/outputs.hpp"

namespace casmf::sph {

void vtu_header(std::ostream& o, std::size_t N) {
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
       "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\""
    << N << "\" NumberOfCells=\"" << N << "\">\n<PointData>\n";
}

void vtu_points_and_cells(std::ostream& o, const std::vector<double>& x,
                          const std::vector<double>& y, std::size_t N) {
  for (std::size_t i = 0; i < N; ++i) o << x[i] << " " << y[i] << " 0\n";
  o << "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << i << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << i + 1 << "\n";
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o << "1\n";
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
}

namespace {
// Appends v as printf's %.10g (what an ostream of precision 10 writes; to_chars is specified as
// printf in the C locale, and is several times faster than the stream).
void put(std::string& o, double v) {
  char b[32];
  o.append(b, std::to_chars(b, b + sizeof b, v, std::chars_format::general, 10).ptr);
}
template <class I>
void put_int(std::string& o, I v) {
  char b[24];
  o.append(b, std::to_chars(b, b + sizeof b, v).ptr);
}
}  // namespace

void OutputWriter::vtu(double t) {
  if (dir_.empty() || m_.scene.vtu_interval_s < 0.0) return;
  const auto& P = m_.P();
  const auto v = field_values();
  const std::size_t N = P.size();
  std::ostringstream head;
  vtu_header(head, N);
  std::string o = head.str();
  o.reserve(N * (fields_.size() + 6) * 14);
  for (std::size_t f = 0; f < fields_.size(); ++f) {
    o += "<DataArray type=\"Float64\" Name=\"" + fields_[f] + "\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < N; ++i) put(o, v[f][i]), o += '\n';
    o += "</DataArray>\n";
  }
  o += "<DataArray type=\"Int32\" Name=\"kind\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) put_int(o, int(P.kind[i])), o += '\n';
  o += "</DataArray>\n<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) put_int(o, P.material[i]), o += '\n';
  o += "</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" "
       "NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) put(o, P.x[0][i]), o += ' ', put(o, P.x[1][i]), o += " 0\n";
  // the rest as vtu_points_and_cells writes it
  o += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" "
       "format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) put_int(o, i), o += '\n';
  o += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) put_int(o, i + 1), o += '\n';
  o += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < N; ++i) o += "1\n";
  o += "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  char name[64];
  std::snprintf(name, sizeof name, "particles/step_%05zu.vtu", vtus_.size());
  rewrite(name, o);
  vtus_.emplace_back(t, name);
  std::ostringstream pvd;
  pvd.precision(12);
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& [time, file] : vtus_)
    pvd << "<DataSet timestep=\"" << time << "\" part=\"0\" file=\"" << file << "\"/>\n";
  pvd << "</Collection>\n</VTKFile>\n";
  rewrite("particles.pvd", pvd.str());
}

}  // namespace casmf::sph
