#include "export/vtu.h"

#include <Eigen/Core>
#include <cstdint>
#include <fmt/format.h>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "engine/bodies.h"
#include "engine/scene.h"
#include "io/atomic_file.h"

namespace hertzmorph::io {
namespace {

constexpr int kVtkVertex = 1;
constexpr int kVtkLine = 3;

// Builds one file's text. Doubles are written with 17 significant digits (they round-trip).
class Writer {
 public:
  std::string text;

  template <typename... Args>
  void put(fmt::format_string<Args...> format, Args&&... args) {
    fmt::format_to(std::back_inserter(text), format, std::forward<Args>(args)...);
  }

  void header(double time) {
    put("<?xml version=\"1.0\"?>\n");
    put("<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
    put("  <UnstructuredGrid>\n");
    put("    <FieldData>\n");
    put("      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">\n");
    put("        {:.17g}\n", time);
    put("      </DataArray>\n");
    put("    </FieldData>\n");
  }

  void footer() { put("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n"); }

  void open_array(const char* type, const char* name, int components) {
    put("        <DataArray type=\"{}\" Name=\"{}\"", type, name);
    if (components != 1) put(" NumberOfComponents=\"{}\"", components);
    put(" format=\"ascii\">\n");
  }
  void close_array() { put("        </DataArray>\n"); }

  void row(const Eigen::Vector3d& v) { put("          {:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z()); }

  // A Float64 array of n tuples of 3 (get(i) -> Vector3d).
  template <typename Get>
  void vectors(const char* name, std::size_t n, Get get) {
    open_array("Float64", name, 3);
    for (std::size_t i = 0; i < n; ++i) row(get(i));
    close_array();
  }
  template <typename Get>
  void scalars(const char* name, std::size_t n, Get get) {
    open_array("Float64", name, 1);
    for (std::size_t i = 0; i < n; ++i) put("          {:.17g}\n", get(i));
    close_array();
  }
  template <typename Get>
  void integers(const char* name, std::size_t n, Get get) {
    open_array("Int32", name, 1);
    for (std::size_t i = 0; i < n; ++i) put("          {}\n", static_cast<std::int32_t>(get(i)));
    close_array();
  }

  // The Cells block: cells of `points_per_cell` consecutive points each, all of one type.
  void cells(std::size_t n, int points_per_cell, int type) {
    put("      <Cells>\n");
    open_array("Int64", "connectivity", 1);
    for (std::size_t i = 0; i < n * static_cast<std::size_t>(points_per_cell); ++i) put("          {}\n", i);
    close_array();
    open_array("Int64", "offsets", 1);
    for (std::size_t i = 1; i <= n; ++i) put("          {}\n", i * static_cast<std::size_t>(points_per_cell));
    close_array();
    open_array("UInt8", "types", 1);
    for (std::size_t i = 0; i < n; ++i) put("          {}\n", type);
    close_array();
    put("      </Cells>\n");
  }
};

// For file names inside an XML attribute.
std::string xml_escaped(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace

void write_bodies_vtu(const std::string& path, const engine::Bodies& bodies, double time) {
  const std::size_t n = bodies.size();
  Writer w;
  w.text.reserve(1024 + n * 1200);
  w.header(time);
  w.put("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  w.put("      <Points>\n");
  w.vectors("Points", n, [&](std::size_t i) { return bodies.position[i]; });
  w.put("      </Points>\n");
  w.cells(n, 1, kVtkVertex);

  w.put("      <PointData Vectors=\"velocity\" Tensors=\"orientation\" Scalars=\"equivalent_diameter\">\n");
  w.vectors("velocity", n, [&](std::size_t i) { return bodies.velocity[i]; });
  w.vectors("angular_velocity", n, [&](std::size_t i) { return bodies.angular_velocity(i); });
  w.vectors("semi_axes", n, [&](std::size_t i) {
    return Eigen::Vector3d(bodies.axes[i].a, bodies.axes[i].b, bodies.axes[i].c);
  });
  // R diag(a, b, c), column by column (vtkTensorGlyph reads components 0-2 as the first column).
  w.open_array("Float64", "orientation", 9);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d m =
        bodies.rotation(i) * Eigen::Vector3d(bodies.axes[i].a, bodies.axes[i].b, bodies.axes[i].c).asDiagonal();
    w.put("         ");
    for (int column = 0; column < 3; ++column)
      for (int r = 0; r < 3; ++r) w.put(" {:.17g}", m(r, column));
    w.put("\n");
  }
  w.close_array();
  w.scalars("equivalent_diameter", n, [&](std::size_t i) { return bodies.shape[i].equivalent_diameter; });
  w.integers("id", n, [](std::size_t i) { return i; });
  w.vectors("force", n, [&](std::size_t i) { return bodies.force[i]; });
  w.vectors("torque", n, [&](std::size_t i) { return bodies.torque[i]; });
  w.put("      </PointData>\n");
  w.footer();
  write_file_atomically(path, w.text);
}

void write_bodies_vtu(const std::string& path, const engine::Scene& scene) {
  write_bodies_vtu(path, scene.bodies, scene.time());
}

void write_contacts_vtu(const std::string& path, const engine::Scene& scene, double time) {
  const engine::Bodies& bodies = scene.bodies;
  std::vector<const engine::ContactRecord*> active;
  for (const engine::ContactRecord& c : scene.contacts())
    if (c.active) active.push_back(&c);
  const std::size_t n = active.size();

  Writer w;
  w.text.reserve(1024 + n * 1500);
  w.header(time);
  w.put("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", 2 * n, n);
  w.put("      <Points>\n");
  w.open_array("Float64", "Points", 3);
  for (const engine::ContactRecord* c : active) {
    w.row(c->wall >= 0 ? c->contact_point : bodies.position[c->a]);
    w.row(bodies.position[c->b]);
  }
  w.close_array();
  w.put("      </Points>\n");
  w.cells(n, 2, kVtkLine);

  // The force on end 2 in local axes (normal, shear_s, shear_t).
  std::vector<Eigen::Vector3d> local(n);
  for (std::size_t i = 0; i < n; ++i) local[i] = active[i]->local_force;

  w.put("      <CellData Vectors=\"force\" Scalars=\"normal_force\" Normals=\"normal\">\n");
  w.vectors("normal", n, [&](std::size_t i) { return active[i]->axes.normal; });
  w.scalars("normal_force", n, [&](std::size_t i) { return local[i].x(); });
  w.vectors("shear_force", n, [&](std::size_t i) {
    return Eigen::Vector3d(local[i].y() * active[i]->axes.shear_s + local[i].z() * active[i]->axes.shear_t);
  });
  w.vectors("force", n, [&](std::size_t i) { return active[i]->axes.to_global(local[i]); });
  w.scalars("overlap", n, [&](std::size_t i) { return -active[i]->gap; });
  w.vectors("contact_point", n, [&](std::size_t i) { return active[i]->contact_point; });
  w.integers("body_1", n, [&](std::size_t i) { return active[i]->wall >= 0 ? -1 : static_cast<std::int64_t>(active[i]->a); });
  w.integers("body_2", n, [&](std::size_t i) { return active[i]->b; });
  w.integers("wall", n, [&](std::size_t i) { return active[i]->wall; });
  w.put("      </CellData>\n");
  w.footer();
  write_file_atomically(path, w.text);
}

void write_contacts_vtu(const std::string& path, const engine::Scene& scene) {
  write_contacts_vtu(path, scene, scene.time());
}

void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries) {
  Writer w;
  w.put("<?xml version=\"1.0\"?>\n");
  w.put("<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n");
  w.put("  <Collection>\n");
  for (const PvdEntry& e : entries)
    w.put("    <DataSet timestep=\"{:.17g}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", e.time, e.part,
          xml_escaped(e.file));
  w.put("  </Collection>\n");
  w.put("</VTKFile>\n");
  write_file_atomically(path, w.text);
}

}  // namespace hertzmorph::io
