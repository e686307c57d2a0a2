// ParaView / VTK output: XML UnstructuredGrid files (.vtu, ASCII, inline) of the bodies and the
// contacts, and a .pvd collection that loads a series of them as one time-dependent data set.
//
// Every double is printed to 17 significant digits, so the files read back bit for bit. Each file
// is written whole or not at all (write_file_atomically); a failure throws std::runtime_error
// naming the path. Every file carries FieldData TIME (one Float64), the simulated time in s.
// Values are written as they are: a non-finite one appears as nan or inf, which VTK's ASCII
// reader does not accept (the engine stops before a state becomes non-finite).
//
// Viewing the bodies as ellipsoids in ParaView: Tensor Glyph on a bodies file, Tensors =
// orientation, Glyph Type = Sphere with Radius 1 (or keep 0.5 and Scale Factor 2), Extract
// Eigenvalues OFF, Limit Scaling By Eigenvalues OFF, Scale Factor 1. With Extract Eigenvalues OFF
// vtkTensorGlyph takes the tensor's columns as the glyph's axes and their lengths as its scales, so
// the unit sphere becomes R diag(a, b, c) (unit sphere) = the body.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace hertzmorph::engine {
struct Bodies;
struct PeriodicCell;
class Scene;
}  // namespace hertzmorph::engine

namespace hertzmorph::io {

// One VTK_VERTEX cell per body at its centre. PointData (one tuple per body, in body order):
//   velocity (3, m/s), angular_velocity (3, rad/s, world), semi_axes (3: a, b, c, m),
//   orientation (9: the tensor R diag(a, b, c), R the body -> world rotation; its columns are the
//     body's x, y, z axes scaled by a, b, c; written column by column, components 0-2 are the
//     first column, as vtkTensorGlyph reads them), equivalent_diameter (m), id (Int32, the index),
//   force (3, N) and torque (3, N m): the resultants of the last force computation.
// Active attributes: Vectors = velocity, Tensors = orientation, Scalars = equivalent_diameter.
void write_bodies_vtu(const std::string& path, const engine::Bodies& bodies, double time);

// The scene's bodies, at the scene's time. In a periodic cell every body that reaches across a face
// (its bounding sphere, the longest semi-axis, beyond 0 or L on an axis) is drawn again at each
// image that reaches into the cell (periodic_image_shifts), so that the cell looks whole in
// ParaView: those images follow the bodies (n + images points); `id` is the body each point draws
// and an extra PointData array `image` (Int32) is 0 for the body itself, 1 for an image. Clip or
// threshold on `image` to see the bodies alone.
void write_bodies_vtu(const std::string& path, const engine::Scene& scene);

// The image shifts k (each component -1, 0 or +1; never all zero) at which a body at `centre`
// (in [0, L)) with bounding radius `radius` (m) also reaches into the cell [0, L]: +1 on an axis
// where centre_k < radius, -1 where centre_k > L_k - radius, and every combination of those.
std::vector<Eigen::Vector3i> periodic_image_shifts(const engine::PeriodicCell& cell, const Eigen::Vector3d& centre,
                                                   double radius);

// The periodic cell as one VTK_HEXAHEDRON from (0, 0, 0) to (L_x, L_y, L_z) (ParaView: Outline or
// Wireframe); CellData lengths (3, m) and strain_rate (3, 1/s).
void write_cell_vtu(const std::string& path, const engine::PeriodicCell& cell, double time);

// One VTK_LINE cell per active contact, from end 1 to end 2: the centres of bodies a and b (in a
// periodic cell, b's image nearest a, so a contact across a face is a short line that leaves the
// cell), or for a body-wall contact from the contact point to the body's centre. Each line has its own two points.
// CellData (one tuple per active contact, in the scene's contact order):
//   normal (3, unit, global, from end 1 to end 2), normal_force (N, > 0 compressive),
//   shear_force (3, N, global), force (3, N, global: the force on end 2 = normal_force normal +
//   shear_force), overlap (m, = -gap; < 0 for a contact within the detection margin but apart),
//   contact_point (3, m), body_1 (Int32, body a; -1 for a wall contact), body_2 (Int32, body b),
//   wall (Int32, the wall's index; -1 for a body pair).
// Active attributes: Vectors = force, Scalars = normal_force, Normals = normal.
void write_contacts_vtu(const std::string& path, const engine::Scene& scene, double time);

// The scene's contacts, at the scene's time.
void write_contacts_vtu(const std::string& path, const engine::Scene& scene);

// One data set of a .pvd collection. file is as ParaView will open it: relative paths are relative
// to the .pvd's directory. Entries with the same time and different parts load as one multiblock
// (e.g. part 0 the bodies, part 1 the contacts).
struct PvdEntry {
  double time = 0.0;  // s
  std::string file;
  int part = 0;
};

// A Collection file listing the entries in the order given (ParaView sorts them by time).
void write_pvd(const std::string& path, const std::vector<PvdEntry>& entries);

}  // namespace hertzmorph::io
