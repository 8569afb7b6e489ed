#include "railvib/soil/vtu_output.hpp"

#include <fmt/format.h>

#include "railvib/common/errors.hpp"

namespace railvib::soil {

std::vector<std::array<std::int32_t, 4>> surface_faces(const Mesh& mesh) {
  return ground_surface_faces(mesh);
}

void write_surface_vtu(std::ostream& out, const Mesh& mesh, const SurfaceSnapshot& s) {
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n"
      << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", s.nodes.size(),
                     s.faces.size())
      << "      <PointData Vectors=\"velocity_m_per_s\">\n";
  auto vectors = [&](const char* name, const std::vector<std::array<double, 3>>& values) {
    out << fmt::format(
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">\n", name);
    for (const auto& v : values) out << fmt::format("          {:.9g} {:.9g} {:.9g}\n", v[0], v[1], v[2]);
    out << "        </DataArray>\n";
  };
  vectors("velocity_m_per_s", s.velocity_m_per_s);
  vectors("displacement_m", s.displacement_m);
  out << "      </PointData>\n      <Points>\n"
      << "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (auto n : s.nodes) {
    const auto& p = mesh.nodes[static_cast<std::size_t>(n)];
    out << fmt::format("          {:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z());
  }
  out << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& f : s.faces) out << fmt::format("          {} {} {} {}\n", f[0], f[1], f[2], f[3]);
  out << "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < s.faces.size(); ++i) out << fmt::format("          {}\n", 4 * (i + 1));
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < s.faces.size(); ++i) out << "          9\n";  // VTK_QUAD
  out << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

void write_volume_vtu(std::ostream& out, const Mesh& mesh, const Eigen::VectorXd& displacement,
                      const Eigen::VectorXd& velocity, double time_s) {
  const auto dofs = static_cast<Eigen::Index>(3 * mesh.node_count());
  RAILVIB_VERIFY(displacement.size() == dofs && velocity.size() == dofs, "3 values per node");
  RAILVIB_VERIFY(mesh.element_layer.size() == mesh.element_count(), "one layer per element");
  out << "<?xml version=\"1.0\"?>\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "  <UnstructuredGrid>\n    <FieldData>\n"
      << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">\n"
      << fmt::format("        {:.9g}\n", time_s) << "      </DataArray>\n    </FieldData>\n"
      << fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", mesh.node_count(),
                     mesh.element_count())
      << "      <PointData Vectors=\"velocity_m_per_s\">\n";
  auto vectors = [&](const char* name, const Eigen::VectorXd& values) {
    out << fmt::format(
        "        <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">\n", name);
    for (Eigen::Index n = 0; n < dofs; n += 3) {
      out << fmt::format("          {:.9g} {:.9g} {:.9g}\n", values[n], values[n + 1], values[n + 2]);
    }
    out << "        </DataArray>\n";
  };
  vectors("velocity_m_per_s", velocity);
  vectors("displacement_m", displacement);
  out << "      </PointData>\n      <CellData Scalars=\"layer\">\n"
      << "        <DataArray type=\"Int32\" Name=\"layer\" format=\"ascii\">\n";
  for (auto layer : mesh.element_layer) out << fmt::format("          {}\n", layer);
  out << "        </DataArray>\n      </CellData>\n      <Points>\n"
      << "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : mesh.nodes) {
    out << fmt::format("          {:.9g} {:.9g} {:.9g}\n", p.x(), p.y(), p.z());
  }
  out << "        </DataArray>\n      </Points>\n      <Cells>\n"
      << "        <DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& e : mesh.elements) {
    out << fmt::format("          {} {} {} {} {} {} {} {}\n", e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7]);
  }
  out << "        </DataArray>\n        <DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < mesh.element_count(); ++i) out << fmt::format("          {}\n", 8 * (i + 1));
  out << "        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < mesh.element_count(); ++i) out << "          12\n";  // VTK_HEXAHEDRON
  out << "        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
}

void write_pvd(std::ostream& out, const std::vector<double>& times, const std::vector<std::string>& files) {
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (std::size_t i = 0; i < files.size(); ++i) {
    out << fmt::format("    <DataSet timestep=\"{:.9g}\" part=\"0\" file=\"{}\"/>\n", times[i], files[i]);
  }
  out << "  </Collection>\n</VTKFile>\n";
}

}  // namespace railvib::soil
