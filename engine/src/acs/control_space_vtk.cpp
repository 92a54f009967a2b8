// VTK XML UnstructuredGrid export: leaves as VTK_HEXAHEDRON (type 12). Leaves next to finer
// ones share only their corners with them (hanging nodes), which ParaView displays fine.

#include <fstream>
#include <sstream>
#include <vector>

#include "acsmesh/control_space_io.hpp"
#include "acsmesh/input_error.hpp"

namespace acsmesh {

std::string control_space_vtu(const ControlSpace& cs) {
  std::vector<Eigen::Vector3d> pos;
  std::vector<Metric> met;
  cs.for_each_node([&](std::int64_t, const Eigen::Vector3d& p, const Metric& m) {
    pos.push_back(p);
    met.push_back(m);
  });
  std::vector<std::int64_t> conn;
  std::vector<int> depth;
  // Our corner i has bit 0 = +x, bit 1 = +y, bit 2 = +z; VTK runs round the bottom then top.
  constexpr int kVtkOrder[8] = {0, 1, 3, 2, 4, 5, 7, 6};
  cs.for_each_leaf([&](const ControlSpaceLeaf& l) {
    for (int i : kVtkOrder) conn.push_back(l.corners[i]);
    depth.push_back(l.depth);
  });
  std::ostringstream o;
  o.precision(17);
  const std::size_t cells = depth.size();
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\">\n<UnstructuredGrid>\n"
    << "<Piece NumberOfPoints=\"" << pos.size() << "\" NumberOfCells=\"" << cells << "\">\n"
    << "<PointData Tensors=\"T\" Scalars=\"h_min\">\n"
    << "<DataArray type=\"Float64\" Name=\"T\" NumberOfComponents=\"9\" format=\"ascii\">\n";
  for (const Metric& m : met) {
    const Eigen::Matrix3d& t = m.length_form();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) o << t(r, c) << ' ';
    }
    o << '\n';
  }
  std::vector<Eigen::Vector3d> sizes;
  sizes.reserve(met.size());
  for (const Metric& m : met) sizes.push_back(m.sizes());
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"sizes\" NumberOfComponents=\"3\" "
       "format=\"ascii\">\n";
  for (const auto& h : sizes) o << h(0) << ' ' << h(1) << ' ' << h(2) << '\n';
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"h_min\" format=\"ascii\">\n";
  for (const auto& h : sizes) o << h(0) << '\n';
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"h_max\" format=\"ascii\">\n";
  for (const auto& h : sizes) o << h(2) << '\n';
  o << "</DataArray>\n</PointData>\n<CellData Scalars=\"depth\">\n"
    << "<DataArray type=\"Int32\" Name=\"depth\" format=\"ascii\">\n";
  for (int dpt : depth) o << dpt << '\n';
  o << "</DataArray>\n</CellData>\n<Points>\n"
    << "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : pos) o << p(0) << ' ' << p(1) << ' ' << p(2) << '\n';
  o << "</DataArray>\n</Points>\n<Cells>\n"
    << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < conn.size(); ++i) o << conn[i] << ((i % 8 == 7) ? '\n' : ' ');
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 1; i <= cells; ++i) o << 8 * i << '\n';
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < cells; ++i) o << "12\n";
  o << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return o.str();
}

void write_control_space_vtu(const ControlSpace& cs, const std::filesystem::path& path) {
  const std::string s = control_space_vtu(cs);
  std::ofstream f(path, std::ios::binary);
  f << s;
  if (!f) throw InputError(InputError::Kind::kIo, path.string(), "", "cannot write file");
}

}  // namespace acsmesh
