#include "export/vtu.h"

#include <Eigen/Core>
#include <cstdint>
#include <fmt/format.h>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "engine/bodies.h"
#include "engine/periodic_cell.h"
#include "engine/scene.h"
#include "io/atomic_file.h"

namespace hertzmorph::io {
namespace {

constexpr int kVtkVertex = 1;
constexpr int kVtkLine = 3;
constexpr int kVtkHexahedron = 12;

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

namespace {

// One drawn body: the index of the body it shows and the offset of its image (zero for the body
// itself; k o L for a periodic image).
struct DrawnBody {
  std::size_t body;
  Eigen::Vector3d offset;
  bool ghost;
};

void write_drawn_bodies(const std::string& path, const engine::Bodies& bodies, const std::vector<DrawnBody>& drawn,
                        double time, bool with_image) {
  const std::size_t n = drawn.size();
  Writer w;
  w.text.reserve(1024 + n * 1200);
  w.header(time);
  w.put("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  w.put("      <Points>\n");
  w.vectors("Points", n, [&](std::size_t i) -> Eigen::Vector3d { return bodies.position[drawn[i].body] + drawn[i].offset; });
  w.put("      </Points>\n");
  w.cells(n, 1, kVtkVertex);

  w.put("      <PointData Vectors=\"velocity\" Tensors=\"orientation\" Scalars=\"equivalent_diameter\">\n");
  w.vectors("velocity", n, [&](std::size_t i) { return bodies.velocity[drawn[i].body]; });
  w.vectors("angular_velocity", n, [&](std::size_t i) { return bodies.angular_velocity(drawn[i].body); });
  w.vectors("semi_axes", n, [&](std::size_t i) {
    const SemiAxes& axes = bodies.axes[drawn[i].body];
    return Eigen::Vector3d(axes.a, axes.b, axes.c);
  });
  // R diag(a, b, c), column by column (vtkTensorGlyph reads components 0-2 as the first column).
  w.open_array("Float64", "orientation", 9);
  for (const DrawnBody& d : drawn) {
    const SemiAxes& axes = bodies.axes[d.body];
    const Eigen::Matrix3d m = bodies.rotation(d.body) * Eigen::Vector3d(axes.a, axes.b, axes.c).asDiagonal();
    w.put("         ");
    for (int column = 0; column < 3; ++column)
      for (int r = 0; r < 3; ++r) w.put(" {:.17g}", m(r, column));
    w.put("\n");
  }
  w.close_array();
  w.scalars("equivalent_diameter", n, [&](std::size_t i) { return bodies.shape[drawn[i].body].equivalent_diameter; });
  w.integers("id", n, [&](std::size_t i) { return drawn[i].body; });
  if (with_image) w.integers("image", n, [&](std::size_t i) { return drawn[i].ghost ? 1 : 0; });
  w.vectors("force", n, [&](std::size_t i) { return bodies.force[drawn[i].body]; });
  w.vectors("torque", n, [&](std::size_t i) { return bodies.torque[drawn[i].body]; });
  w.put("      </PointData>\n");
  w.footer();
  write_file_atomically(path, w.text);
}

}  // namespace

void write_bodies_vtu(const std::string& path, const engine::Bodies& bodies, double time) {
  std::vector<DrawnBody> drawn;
  drawn.reserve(bodies.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) drawn.push_back({i, Eigen::Vector3d::Zero(), false});
  write_drawn_bodies(path, bodies, drawn, time, false);
}

std::vector<Eigen::Vector3i> periodic_image_shifts(const engine::PeriodicCell& cell, const Eigen::Vector3d& centre,
                                                   double radius) {
  // Per axis, the shifts whose image reaches into [0, L]: +1 when the body reaches below 0 (its
  // image at x + L reaches below L), -1 when it reaches beyond L.
  int options[3][2];
  int count[3];
  for (int k = 0; k < 3; ++k) {
    count[k] = 0;
    if (centre[k] < radius) options[k][count[k]++] = 1;
    if (centre[k] > cell.lengths[k] - radius) options[k][count[k]++] = -1;
  }
  std::vector<Eigen::Vector3i> shifts;
  for (int i = -1; i < count[0]; ++i)
    for (int j = -1; j < count[1]; ++j)
      for (int k = -1; k < count[2]; ++k) {
        const Eigen::Vector3i shift(i < 0 ? 0 : options[0][i], j < 0 ? 0 : options[1][j], k < 0 ? 0 : options[2][k]);
        if (!shift.isZero()) shifts.push_back(shift);
      }
  return shifts;
}

void write_bodies_vtu(const std::string& path, const engine::Scene& scene) {
  if (!scene.cell) {
    write_bodies_vtu(path, scene.bodies, scene.time());
    return;
  }
  const engine::Bodies& bodies = scene.bodies;
  std::vector<DrawnBody> drawn;
  drawn.reserve(bodies.size() + bodies.size() / 2);
  for (std::size_t i = 0; i < bodies.size(); ++i) drawn.push_back({i, Eigen::Vector3d::Zero(), false});
  for (std::size_t i = 0; i < bodies.size(); ++i)
    for (const Eigen::Vector3i& shift : periodic_image_shifts(*scene.cell, bodies.position[i], bodies.bounding_radius[i]))
      drawn.push_back({i, engine::image_offset(*scene.cell, shift), true});
  write_drawn_bodies(path, bodies, drawn, scene.time(), true);
}

void write_cell_vtu(const std::string& path, const engine::PeriodicCell& cell, double time) {
  Writer w;
  w.header(time);
  w.put("    <Piece NumberOfPoints=\"8\" NumberOfCells=\"1\">\n");
  w.put("      <Points>\n");
  // VTK_HEXAHEDRON's order: the bottom face (z = 0) counter-clockwise seen from above, then the top.
  const Eigen::Vector3d& l = cell.lengths;
  const Eigen::Vector3d corners[8] = {{0, 0, 0},           {l.x(), 0, 0},           {l.x(), l.y(), 0},           {0, l.y(), 0},
                                      {0, 0, l.z()},       {l.x(), 0, l.z()},       {l.x(), l.y(), l.z()},       {0, l.y(), l.z()}};
  w.vectors("Points", 8, [&](std::size_t i) { return corners[i]; });
  w.put("      </Points>\n");
  w.cells(1, 8, kVtkHexahedron);
  w.put("      <CellData Vectors=\"strain_rate\">\n");
  w.vectors("lengths", 1, [&](std::size_t) { return cell.lengths; });
  w.vectors("strain_rate", 1, [&](std::size_t) { return cell.strain_rate; });
  w.put("      </CellData>\n");
  w.footer();
  write_file_atomically(path, w.text);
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
    // In a periodic cell, b's image nearest a (a line across a face, not across the cell).
    w.row(c->wall < 0 && scene.cell ? Eigen::Vector3d(bodies.position[c->a] + engine::minimum_image(*scene.cell, bodies.position[c->b] - bodies.position[c->a]))
                                    : bodies.position[c->b]);
  }
  w.close_array();
  w.put("      </Points>\n");
  w.cells(n, 2, kVtkLine);

  // The force on end 2 in local axes (normal, shear_s, shear_t).
  std::vector<Eigen::Vector3d> local(n);
  std::vector<plugin::LocalAxes> axes(n);  // the fast kernel's: a frame of each contact's plane
  for (std::size_t i = 0; i < n; ++i) {
    local[i] = scene.contact_table().local_force(*active[i]);
    axes[i] = scene.contact_table().axes(*active[i]);
  }

  w.put("      <CellData Vectors=\"force\" Scalars=\"normal_force\" Normals=\"normal\">\n");
  w.vectors("normal", n, [&](std::size_t i) { return axes[i].normal; });
  w.scalars("normal_force", n, [&](std::size_t i) { return local[i].x(); });
  w.vectors("shear_force", n, [&](std::size_t i) {
    return Eigen::Vector3d(local[i].y() * axes[i].shear_s + local[i].z() * axes[i].shear_t);
  });
  w.vectors("force", n, [&](std::size_t i) { return axes[i].to_global(local[i]); });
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
