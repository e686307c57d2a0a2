// The ParaView writers: the files are read back as text and their arrays checked against values
// computed here.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "engine/bodies.h"
#include "engine/periodic_cell.h"
#include "engine/scene.h"
#include "host/plugin_library.h"
#include "export/vtu.h"

using namespace hertzmorph;
namespace fs = std::filesystem;

namespace {

// A fresh directory under the system's temporary directory, removed at the end of the test.
struct TempDir {
  fs::path path;
  TempDir() {
    // The process and the clock: unique across concurrent test processes and within one.
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path = fs::temp_directory_path() / ("hertzmorph_test_vtu_" + std::to_string(::getpid()) + "_" + std::to_string(stamp));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  bool has_temporary_files() const {
    for (const auto& entry : fs::directory_iterator(path))
      if (entry.path().extension() == ".tmp") return true;
    return false;
  }
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The opening tag of the DataArray named `name` (its attributes), and its values.
std::string array_tag(const std::string& text, const std::string& name) {
  const std::size_t at = text.find("Name=\"" + name + "\"");
  REQUIRE(at != std::string::npos);
  const std::size_t begin = text.rfind("<DataArray", at);
  const std::size_t end = text.find('>', at);
  REQUIRE(begin != std::string::npos);
  REQUIRE(end != std::string::npos);
  return text.substr(begin, end - begin + 1);
}

std::vector<double> array_values(const std::string& text, const std::string& name) {
  const std::size_t at = text.find("Name=\"" + name + "\"");
  REQUIRE(at != std::string::npos);
  const std::size_t begin = text.find('>', at) + 1;
  const std::size_t end = text.find("</DataArray>", begin);
  REQUIRE(end != std::string::npos);
  std::istringstream in(text.substr(begin, end - begin));
  std::vector<double> values;
  std::string word;
  while (in >> word) values.push_back(std::stod(word));
  return values;
}

// Opening and closing tags balance (enough of well-formedness for these flat files).
void check_balanced(const std::string& text) {
  CHECK(text.rfind("<?xml version=\"1.0\"?>", 0) == 0);
  for (const char* tag : {"VTKFile", "UnstructuredGrid", "Piece", "Points", "Cells", "DataArray", "FieldData"})
    CHECK(count(text, std::string("<") + tag + " ") + count(text, std::string("<") + tag + ">") ==
          count(text, std::string("</") + tag + ">"));
}

const host::PluginLibrary& library() {
  static const host::PluginLibrary loaded(HERTZMORPH_TEST_PLUGIN_PATH);
  return loaded;
}

}  // namespace

TEST_CASE("bodies VTU: points, arrays and the orientation tensor R diag(a, b, c)") {
  TempDir dir;
  engine::Bodies bodies;
  const ShapeParameters shape{0.4, 0.3, 0.01};  // a = 0.4 c, b = 0.75 c: three different semi-axes
  const Eigen::Vector3d p0(0.0, 0.0, 0.0), p1(0.02, -0.01, 0.005);
  bodies.add(ShapeParameters{1.0, 1.0, 0.008}, 2500.0, p0);
  // 90 degrees about z: body x -> world y, body y -> world -x, body z -> world z.
  bodies.add(shape, 2500.0, p1, Eigen::Quaterniond(Eigen::AngleAxisd(kPi / 2.0, Eigen::Vector3d::UnitZ())));
  bodies.velocity[1] = Eigen::Vector3d(0.1, -0.2, 0.3);
  bodies.set_angular_velocity(1, Eigen::Vector3d(1.0, 2.0, -3.0));
  const double time = 1.0 / 3.0;

  const std::string path = dir.file("bodies_0000.vtu");
  io::write_bodies_vtu(path, bodies, time);
  const std::string text = read_text(path);
  check_balanced(text);
  CHECK(text.find("type=\"UnstructuredGrid\"") != std::string::npos);
  CHECK(text.find("NumberOfPoints=\"2\"") != std::string::npos);
  CHECK(text.find("NumberOfCells=\"2\"") != std::string::npos);
  CHECK(text.find("Tensors=\"orientation\"") != std::string::npos);
  CHECK_FALSE(dir.has_temporary_files());

  // 17 significant digits: every double reads back exactly.
  const std::vector<double> time_values = array_values(text, "TIME");
  REQUIRE(time_values.size() == 1);
  CHECK(time_values[0] == time);
  const std::vector<double> points = array_values(text, "Points");
  REQUIRE(points.size() == 6);
  for (int k = 0; k < 3; ++k) {
    CHECK(points[k] == p0[k]);
    CHECK(points[3 + k] == p1[k]);
  }
  CHECK(array_values(text, "types") == std::vector<double>{1, 1});  // VTK_VERTEX
  CHECK(array_values(text, "offsets") == std::vector<double>{1, 2});
  CHECK(array_values(text, "connectivity") == std::vector<double>{0, 1});

  const SemiAxes axes = semi_axes_eq5(shape);
  const double a = axes.a, b = axes.b, c = axes.c;
  CHECK(array_values(text, "semi_axes") ==
        std::vector<double>{bodies.axes[0].a, bodies.axes[0].b, bodies.axes[0].c, a, b, c});
  const std::vector<double> velocity = array_values(text, "velocity");
  REQUIRE(velocity.size() == 6);
  CHECK(velocity[3] == 0.1);
  CHECK(velocity[4] == -0.2);
  CHECK(velocity[5] == 0.3);
  const std::vector<double> omega = array_values(text, "angular_velocity");
  REQUIRE(omega.size() == 6);
  CHECK(omega[3] == Approx(1.0).epsilon(1e-12));
  CHECK(omega[4] == Approx(2.0).epsilon(1e-12));
  CHECK(omega[5] == Approx(-3.0).epsilon(1e-12));
  CHECK(array_values(text, "equivalent_diameter") == std::vector<double>{0.008, 0.01});
  CHECK(array_tag(text, "id").find("type=\"Int32\"") != std::string::npos);
  CHECK(array_values(text, "id") == std::vector<double>{0, 1});

  // The tensor, column by column (components 0-2 = first column, as vtkTensorGlyph reads them).
  CHECK(array_tag(text, "orientation").find("NumberOfComponents=\"9\"") != std::string::npos);
  const std::vector<double> tensor = array_values(text, "orientation");
  REQUIRE(tensor.size() == 18);
  const double r0 = bodies.axes[0].a;  // the sphere, unrotated: r I
  const std::vector<double> expected_sphere{r0, 0, 0, 0, r0, 0, 0, 0, r0};
  // R diag(a, b, c) with R = [[0, -1, 0], [1, 0, 0], [0, 0, 1]]: columns (0, a, 0), (-b, 0, 0), (0, 0, c).
  const std::vector<double> expected_rotated{0, a, 0, -b, 0, 0, 0, 0, c};
  for (int k = 0; k < 9; ++k) {
    INFO("component " << k);
    CHECK(tensor[k] == expected_sphere[k]);  // the identity quaternion's matrix is exact
    CHECK(tensor[9 + k] == Approx(expected_rotated[k]).margin(1e-14 * c));  // cos(pi/2) round-off
  }
}

TEST_CASE("bodies VTU: an empty set is a valid file, and a failure names the path") {
  TempDir dir;
  const std::string path = dir.file("empty.vtu");
  io::write_bodies_vtu(path, engine::Bodies{}, 0.0);
  const std::string text = read_text(path);
  check_balanced(text);
  CHECK(text.find("NumberOfPoints=\"0\"") != std::string::npos);

  const std::string missing = dir.file("no_such_directory/bodies.vtu");
  CHECK_THROWS_AS(io::write_bodies_vtu(missing, engine::Bodies{}, 0.0), std::runtime_error);
  CHECK_THROWS_WITH(io::write_bodies_vtu(missing, engine::Bodies{}, 0.0), Catch::Contains(missing));
  CHECK_FALSE(dir.has_temporary_files());
}

TEST_CASE("contacts VTU: a body pair and a body-wall contact as lines with their forces") {
  TempDir dir;
  const host::ModelPtr prototype = library().create_instance();
  Material material;
  material.friction = 0.0;
  engine::Scene scene(*prototype, material, Convention::paper);
  const ShapeParameters sphere{1.0, 1.0, 0.01};
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0;  // unit, off every axis
  const Eigen::Vector3d centre_a(0.0, 0.0, 0.02), centre_b = centre_a + 0.0099 * direction;
  scene.bodies.add(sphere, 2500.0, centre_a);
  scene.bodies.add(sphere, 2500.0, centre_b);
  const Eigen::Vector3d centre_c(0.1, 0.0, 0.00495);  // 50 um into the floor
  scene.bodies.add(sphere, 2500.0, centre_c);
  scene.walls.push_back(engine::Wall{});  // z = 0, normal +z
  scene.initialise(1e-7);
  REQUIRE(scene.active_contacts() == 2);

  const std::string path = dir.file("contacts_0000.vtu");
  io::write_contacts_vtu(path, scene, 0.25);
  const std::string text = read_text(path);
  check_balanced(text);
  CHECK_FALSE(dir.has_temporary_files());
  CHECK(text.find("NumberOfPoints=\"4\"") != std::string::npos);
  CHECK(text.find("NumberOfCells=\"2\"") != std::string::npos);
  CHECK(array_values(text, "TIME") == std::vector<double>{0.25});
  CHECK(array_values(text, "types") == std::vector<double>{3, 3});  // VTK_LINE
  CHECK(array_values(text, "offsets") == std::vector<double>{2, 4});
  CHECK(array_values(text, "connectivity") == std::vector<double>{0, 1, 2, 3});

  const std::vector<double> points = array_values(text, "Points");
  const std::vector<double> normal = array_values(text, "normal");
  const std::vector<double> normal_force = array_values(text, "normal_force");
  const std::vector<double> shear = array_values(text, "shear_force");
  const std::vector<double> force = array_values(text, "force");
  const std::vector<double> overlap = array_values(text, "overlap");
  const std::vector<double> contact_point = array_values(text, "contact_point");
  const std::vector<double> body_1 = array_values(text, "body_1");
  const std::vector<double> body_2 = array_values(text, "body_2");
  const std::vector<double> wall = array_values(text, "wall");
  REQUIRE(points.size() == 12);
  REQUIRE(normal.size() == 6);
  REQUIRE(normal_force.size() == 2);
  REQUIRE(shear.size() == 6);
  REQUIRE(force.size() == 6);
  REQUIRE(overlap.size() == 2);
  REQUIRE(contact_point.size() == 6);
  REQUIRE(wall.size() == 2);
  REQUIRE(body_1.size() == 2);
  REQUIRE(body_2.size() == 2);

  const int pair = wall[0] < 0 ? 0 : 1, floor = 1 - pair;
  // The body pair: a line from a's centre to b's, the normal from a to b, compressive.
  CHECK(wall[pair] == -1);
  CHECK(body_1[pair] == 0);
  CHECK(body_2[pair] == 1);
  for (int k = 0; k < 3; ++k) {
    CHECK(points[6 * pair + k] == centre_a[k]);
    CHECK(points[6 * pair + 3 + k] == centre_b[k]);
    CHECK(normal[3 * pair + k] == Approx(direction[k]).margin(1e-9));
  }
  CHECK(normal_force[pair] > 0.0);
  CHECK(overlap[pair] == Approx(1e-4).epsilon(1e-6));
  for (int k = 0; k < 3; ++k) {
    CHECK(force[3 * pair + k] == Approx(normal_force[pair] * direction[k] + shear[3 * pair + k]).epsilon(1e-9));
    CHECK(shear[3 * pair + k] == Approx(0.0).margin(1e-9 * normal_force[pair]));  // at rest: no shear
    CHECK(contact_point[3 * pair + k] == Approx((centre_a[k] + centre_b[k]) / 2.0).margin(1e-12));
  }
  // The force on body b as the scene applied it (b has no other contact and no gravity).
  for (int k = 0; k < 3; ++k) CHECK(force[3 * pair + k] == Approx(scene.bodies.force[1][k]).epsilon(1e-12));

  // The body-wall contact: from the contact point to the body's centre, along the wall's normal.
  CHECK(wall[floor] == 0);
  CHECK(body_1[floor] == -1);
  CHECK(body_2[floor] == 2);
  for (int k = 0; k < 3; ++k) {
    CHECK(points[6 * floor + k] == contact_point[3 * floor + k]);
    CHECK(points[6 * floor + 3 + k] == centre_c[k]);
  }
  CHECK(normal[3 * floor + 2] == Approx(1.0));
  CHECK(normal_force[floor] > 0.0);
  CHECK(force[3 * floor + 2] == Approx(normal_force[floor]));
  CHECK(overlap[floor] == Approx(5e-5).epsilon(1e-6));
  CHECK(contact_point[3 * floor + 2] == Approx(-2.5e-5).epsilon(1e-6));

  // The scene's own time by default.
  io::write_contacts_vtu(path, scene);
  CHECK(array_values(read_text(path), "TIME") == std::vector<double>{0.0});
}

TEST_CASE("contacts VTU: no active contact is an empty, valid file") {
  TempDir dir;
  const host::ModelPtr prototype = library().create_instance();
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  scene.bodies.add(ShapeParameters{1.0, 1.0, 0.01}, 2500.0, Eigen::Vector3d::Zero());
  scene.bodies.add(ShapeParameters{1.0, 1.0, 0.01}, 2500.0, Eigen::Vector3d(0.02, 0.0, 0.0));
  scene.initialise(1e-7);
  const std::string path = dir.file("contacts.vtu");
  io::write_contacts_vtu(path, scene, 0.0);
  const std::string text = read_text(path);
  check_balanced(text);
  CHECK(text.find("NumberOfPoints=\"0\" NumberOfCells=\"0\"") != std::string::npos);
  CHECK(array_values(text, "normal_force").empty());
}

TEST_CASE("periodic VTU: image shifts of a body reaching across faces") {
  engine::PeriodicCell cell;
  cell.lengths = Eigen::Vector3d(0.01, 0.02, 0.03);
  using Shifts = std::vector<Eigen::Vector3i>;
  // Inside by more than the radius on every axis: none.
  CHECK(io::periodic_image_shifts(cell, Eigen::Vector3d(0.005, 0.01, 0.015), 0.001).empty());
  // 0.5 mm from x = 0 with a 1 mm radius: the image one cell along +x (it reaches in below x = L).
  CHECK(io::periodic_image_shifts(cell, Eigen::Vector3d(0.0005, 0.01, 0.015), 0.001) == Shifts{{1, 0, 0}});
  // Near x = L and y = L: -x, -y and the corner image -x -y.
  Shifts corner = io::periodic_image_shifts(cell, Eigen::Vector3d(0.0095, 0.0195, 0.015), 0.001);
  std::sort(corner.begin(), corner.end(), [](const Eigen::Vector3i& p, const Eigen::Vector3i& q) {
    return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3);
  });
  CHECK(corner == Shifts{{-1, -1, 0}, {-1, 0, 0}, {0, -1, 0}});
  // Within the radius of both x faces (a body as long as the cell): both images on x.
  CHECK(io::periodic_image_shifts(cell, Eigen::Vector3d(0.005, 0.01, 0.015), 0.006).size() == 2);
  // Near all three low faces: 2^3 - 1 = 7 images.
  CHECK(io::periodic_image_shifts(cell, Eigen::Vector3d(0.0001, 0.0001, 0.0001), 0.001).size() == 7);
}

TEST_CASE("periodic VTU: bodies drawn with their images across faces, contacts to the nearest image, the cell") {
  TempDir dir;
  const host::ModelPtr prototype = library().create_instance();
  engine::Scene scene(*prototype, Material{}, Convention::paper);
  // L = 2^-6 m and positions in multiples of u = 2^-14 m: every image and separation is exact.
  const double length = 0.015625, u = 1.0 / 16384.0;
  engine::PeriodicCell cell;
  cell.lengths = Eigen::Vector3d::Constant(length);
  scene.cell = cell;
  const ShapeParameters sphere{1.0, 1.0, 0.002};  // radius 1 mm = 16.384 u
  // a: 16 u from x = 0 (reaches below 0: one image at +L on x); b: 16 u below x = L (reaches beyond L:
  // one image at -L). Through the x face they are 32 u = 1.953 mm apart: overlapping by 47 um.
  // c: in the middle, touching nothing and no face.
  const Eigen::Vector3d xa(16 * u, 128 * u, 128 * u), xb(length - 16 * u, 128 * u, 128 * u), xc(128 * u, 60 * u, 200 * u);
  scene.bodies.add(sphere, 2500.0, xa);
  scene.bodies.add(sphere, 2500.0, xb);
  scene.bodies.add(sphere, 2500.0, xc);
  scene.initialise(1e-7);
  REQUIRE(scene.active_contacts() == 1);

  io::write_bodies_vtu(dir.file("bodies.vtu"), scene);
  const std::string bodies_text = read_text(dir.file("bodies.vtu"));
  check_balanced(bodies_text);
  CHECK(bodies_text.find("NumberOfPoints=\"5\"") != std::string::npos);  // 3 bodies, 2 images
  CHECK(array_values(bodies_text, "id") == std::vector<double>{0, 1, 2, 0, 1});
  CHECK(array_values(bodies_text, "image") == std::vector<double>{0, 0, 0, 1, 1});
  const std::vector<double> points = array_values(bodies_text, "Points");
  REQUIRE(points.size() == 15);
  CHECK(points[9] == xa.x() + length);  // a's image
  CHECK(points[12] == xb.x() - length);  // b's image
  CHECK(points[10] == xa.y());
  CHECK(array_values(bodies_text, "equivalent_diameter") == std::vector<double>{0.002, 0.002, 0.002, 0.002, 0.002});

  io::write_contacts_vtu(dir.file("contacts.vtu"), scene);
  const std::string contacts_text = read_text(dir.file("contacts.vtu"));
  const std::vector<double> line = array_values(contacts_text, "Points");
  REQUIRE(line.size() == 6);
  // From a's centre to b's image nearest a, 32 u along -x (not across the cell to b itself).
  const Eigen::Vector3d a_end(line[0], line[1], line[2]), b_end(line[3], line[4], line[5]);
  const int first = array_values(contacts_text, "body_1")[0] == 0 ? 0 : 1;  // the pair's order (a, b) or (b, a)
  const Eigen::Vector3d expected_a = first == 0 ? xa : xb;
  const Eigen::Vector3d expected_b = first == 0 ? Eigen::Vector3d(xa.x() - 32 * u, xa.y(), xa.z())
                                                : Eigen::Vector3d(xb.x() + 32 * u, xb.y(), xb.z());
  CHECK(a_end == expected_a);
  CHECK(b_end == expected_b);
  CHECK(array_values(contacts_text, "overlap")[0] == Approx(2e-3 - 32 * u).epsilon(1e-9));

  engine::PeriodicCell deforming = cell;
  deforming.strain_rate = Eigen::Vector3d(0.5, 0.5, -1.0);
  io::write_cell_vtu(dir.file("cell.vtu"), deforming, 0.125);
  const std::string cell_text = read_text(dir.file("cell.vtu"));
  check_balanced(cell_text);
  CHECK(array_values(cell_text, "types") == std::vector<double>{12});  // VTK_HEXAHEDRON
  CHECK(array_values(cell_text, "connectivity") == std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7});
  const std::vector<double> corners = array_values(cell_text, "Points");
  REQUIRE(corners.size() == 24);
  // VTK_HEXAHEDRON: the base (z = 0) counter-clockwise seen from +z, then the top above it.
  const double l = length;
  CHECK(corners == std::vector<double>{0, 0, 0, l, 0, 0, l, l, 0, 0, l, 0, 0, 0, l, l, 0, l, l, l, l, 0, l, l});
  CHECK(array_values(cell_text, "strain_rate") == std::vector<double>{0.5, 0.5, -1.0});
  CHECK(array_values(cell_text, "TIME") == std::vector<double>{0.125});
  CHECK_FALSE(dir.has_temporary_files());
}

TEST_CASE("pvd collection lists the files with their times, escaped") {
  TempDir dir;
  const std::string path = dir.file("series.pvd");
  io::write_pvd(path, {{0.0, "bodies_0000.vtu", 0}, {0.1, "bodies_0001.vtu", 0}, {0.1, "a&b\"c.vtu", 1}});
  const std::string text = read_text(path);
  CHECK(text.rfind("<?xml version=\"1.0\"?>", 0) == 0);
  CHECK(text.find("<VTKFile type=\"Collection\"") != std::string::npos);
  CHECK(count(text, "<DataSet ") == 3);
  CHECK(text.find("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"bodies_0000.vtu\"/>") != std::string::npos);
  CHECK(text.find("timestep=\"0.10000000000000001\" group=\"\" part=\"0\" file=\"bodies_0001.vtu\"") !=
        std::string::npos);
  CHECK(text.find("part=\"1\" file=\"a&amp;b&quot;c.vtu\"") != std::string::npos);
  CHECK_FALSE(dir.has_temporary_files());
}
