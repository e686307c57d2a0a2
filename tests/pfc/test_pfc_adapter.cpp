// Over 600 lines on purpose: every case drives the one adapter through the one fake PFC host, and
// the file is the contract's checklist read top to bottom (docs/pfc.md points here).
// The PFC adapter (contactmodel/pfc) against PFC's contract, driven as PFC drives a contact-model
// DLL, through the fake PFC host of fake_pfc_host.h: loaded by its four C entry points,
// prototype, clone + copy per contact, properties and inheritance from the pieces' surface
// properties, validate, cycles of forceDisplacementLaw, propagateStateInformation, archive,
// moments. The central check feeds the article's two-particle sequence identically to the
// native plugin (dlopen, native interface) and to the adapter, for all ten particles.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "fake_pfc_host.h"
#include "hertzmorph/contact_model_mechanical.h"
#include "host/plugin_library.h"

using namespace fakepfc;
using cmodels3d::ContactModelMechanical;
namespace native = hertzmorph::plugin;

namespace {

const PluginLibrary& pfc_library() {
  static const PluginLibrary library(HERTZMORPH_TEST_PFC_PLUGIN_PATH);
  return library;
}

const hertzmorph::host::PluginLibrary& native_library() {
  static const hertzmorph::host::PluginLibrary library(HERTZMORPH_TEST_PLUGIN_PATH);
  return library;
}

// The prototype PFC registers when it loads the DLL.
const ContactModelMechanical& pfc_prototype() {
  static const ModelPtr prototype(pfc_library().createInstance());
  return *prototype;
}

uint pfc_index(const ContactModelMechanical& model, const char* name) {
  const int index = model.isProperty(name);
  REQUIRE(index > 0);
  return static_cast<uint>(index);
}

double pfc_number(const ContactModelMechanical& model, const char* name, const IContact* c = nullptr) {
  return model.getProperty(pfc_index(model, name), c).toDouble();
}

bool pfc_set(ContactModelMechanical& model, const char* name, const QVariant& value) {
  return model.setProperty(pfc_index(model, name), value);
}

unsigned native_index(const native::ContactModelMechanical& model, const char* name) {
  const unsigned index = model.getPropertyIndex(name);
  REQUIRE(index != 0);
  return index;
}

bool native_set(native::ContactModelMechanical& model, const char* name, const native::PropertyValue& value) {
  return model.setProperty(native_index(model, name), value);
}

bool close(double a, double b, double relative = 1e-12) { return a == b || std::abs(a - b) <= relative * std::abs(b); }

struct Shape {
  std::string name;
  double omega, sphericity, diameter;
};

std::vector<Shape> ten_particles() {
  std::ifstream in(HERTZMORPH_TEST_DATA_DIR "/shapes.json");
  REQUIRE(in.good());
  const nlohmann::json shapes = nlohmann::json::parse(in).at("particles");
  std::vector<Shape> list;
  for (const char* name : {"P1", "P2", "P3", "P4", "P5", "S1", "S2", "S3", "S4", "S5"}) {
    const nlohmann::json& p = shapes.at(name);
    list.push_back({name, p.at("aspect_ratio").get<double>(), p.at("sphericity").get<double>(),
                    p.at("equivalent_diameter").get<double>()});
  }
  return list;
}

// Eq 5 by hand: c = (D_e^3 / 8S)^(1/3), a = Omega c, b = (S / Omega) c.
struct Axes {
  double a, b, c;
};
Axes semi_axes(const Shape& s) {
  const double c = std::cbrt(s.diameter * s.diameter * s.diameter / (8.0 * s.sphericity));
  return {s.omega * c, s.sphericity / s.omega * c, c};
}

// A body-frame point projected along its ray onto the ellipsoid (the test's own projection).
Eigen::Vector3d on_surface(const Axes& e, const DVect& p) {
  const double t = std::sqrt(p.x() * p.x() / (e.a * e.a) + p.y() * p.y() / (e.b * e.b) + p.z() * p.z() / (e.c * e.c));
  return {p.x() / t, p.y() / t, p.z() / t};
}

// Table 1 (data/material_table1.json).
constexpr double kYoung = 1.0e10, kPoisson = 0.3, kDensity = 2500.0, kFriction = 0.3, kDamping = 0.02;
constexpr double kDt = 1e-8;

// Two ellipsoids tip to tip along their c axes: end 1 at the origin, end 2 beyond its tip; both
// bodies at the ellipsoid centres with the same orientation q (body frame -> global; identity by
// default: the pair along global z). Local system: e1 = R z (from 1 to 2), e2 = R x, e3 = R y.
struct TwoParticles {
  explicit TwoParticles(const Shape& s, const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity())
      : shape(s), axes(semi_axes(s)), rotation(q.normalized().toRotationMatrix()), piece1(&body1), piece2(&body2),
        contact(&piece1, &piece2), state(&contact) {
    body1.orientation = body2.orientation = Quat(q.w(), q.x(), q.y(), q.z());
    contact.axes = CAxes(global({0, 0, 1}), global({1, 0, 0}));  // e3 = e1 x e2 = R y
    const double pebble = 1.0 / (0.5 * axes.a);  // what PFC reports: a pebble's curvature
    contact.curvature1 = contact.curvature2 = DVect2(pebble, pebble);
    for (Piece* p : {&piece1, &piece2}) {
      p->setProperty("hm_emod", kYoung);
      p->setProperty("hm_poiss", kPoisson);
      p->setProperty("fric", 0.0);  // the normal stage is frictionless
      p->setProperty("hm_omega", s.omega);
      p->setProperty("hm_sindex", s.sphericity);
      p->setProperty("hm_de", s.diameter);
    }
    const double mass = kDensity * M_PI * s.diameter * s.diameter * s.diameter / 6.0;
    effective_mass = mass * mass / (mass + mass);  // Eq 18
    place(0.0, 0.0);
  }
  DVect global(const Eigen::Vector3d& body) const {
    const Eigen::Vector3d g = rotation * body;
    return DVect(g.x(), g.y(), g.z());
  }
  Eigen::Vector3d body_frame(const DVect& g) const { return rotation.transpose() * Eigen::Vector3d(g.x(), g.y(), g.z()); }
  // End 2 displaced by x along e2 at this gap; the contact position midway in the overlap.
  void place(double gap, double x) {
    contact.gap = gap;
    body2.position = global({x, 0.0, 2.0 * axes.c + gap});
    contact.position = global({0.5 * x, 0.0, axes.c + 0.5 * gap});
  }
  // The same step for the native interface: body-frame points by the test's own rotation matrix
  // and projection.
  native::ContactState native_state(const DVect& du, bool first) const {
    native::ContactState s;
    s.gap = contact.gap;
    s.relative_translation_increment = {du.x(), du.y(), du.z()};
    for (int end = 0; end < 2; ++end) {
      native::EndGeometry& g = end == 0 ? s.end1 : s.end2;
      g.principal_curvature[0] = g.principal_curvature[1] = contact.curvature1.x();
      const Eigen::Vector3d p = body_frame(contact.position - (end == 0 ? body1 : body2).position);
      g.surface_point_body = on_surface(axes, DVect(p.x(), p.y(), p.z()));
      g.has_surface_point = true;
      g.shear_s_body = body_frame(contact.axes.e2());
      g.shear_t_body = body_frame(contact.axes.e3());
      g.has_shear_axes = true;
    }
    s.effective_mass = effective_mass;
    s.energy_tracking = true;
    s.activated = first;
    return s;
  }
  void pfc_state(const DVect& du, bool first) {
    state.refresh();
    state.relativeTranslationalIncrement_ = du;
    state.inertialMass_ = effective_mass;
    state.trackEnergy_ = true;
    state.setActivated(first);
  }

  Shape shape;
  Axes axes;
  Eigen::Matrix3d rotation;
  Body body1, body2;
  Piece piece1, piece2;
  Contact contact;
  State state;
  double effective_mass = 0.0;
};

}  // namespace

TEST_CASE("PFC exports: name, versions, createInstance, identity") {
  const PluginLibrary& lib = pfc_library();
  CHECK(lib.name() == "contactmodelmechanical3dhertzmorph");
  CHECK(lib.majorVersion() == cmodels3d::ContactModel::getMajorVersion());
  CHECK(lib.minorVersion() == pfc_prototype().getMinorVersion());
  const ContactModelMechanical& proto = pfc_prototype();
  CHECK(proto.getName().toStdString() == "hertzmorph");
  CHECK(proto.getEnergies().toStdString() == "energy-strain,energy-slip,energy-dashpot");
  ModelPtr model(proto.clone());
  model->setIndex(12);
  CHECK(model->getIndex() == 12);
  // Every PFC property maps onto a native one (by name) or is the adapter's own: all readable.
  const QStringList names = proto.getProperties().split(',');
  REQUIRE(names.size() == 29);
  for (int i = 0; i < names.size(); ++i) {
    INFO(names[i].toStdString());
    CHECK(proto.isProperty(names[i]) == i + 1);
    CHECK(proto.isProperty(names[i].toUpper()) == i + 1);  // case-insensitive
    CHECK_NOTHROW(proto.getProperty(static_cast<uint>(i + 1)));
  }
  CHECK(proto.getPropertyReadOnly(pfc_index(proto, "hm_force")));
  CHECK_FALSE(proto.getPropertyReadOnly(pfc_index(proto, "hm_emod1")));
  CHECK_FALSE(proto.getPropertyGlobal(pfc_index(proto, "hm_force")));  // local axes
  CHECK(proto.getPropertyGlobal(pfc_index(proto, "hm_gforce")));
  // Defaults are the native model's: dp_mode 2 (PFC numbering), the article's shear combination.
  CHECK(proto.getProperty(pfc_index(proto, "dp_mode")).toInt() == 2);
  CHECK(proto.getProperty(pfc_index(proto, "hm_shcomb")).toString().toStdString() == "mean");
}

namespace {
int host_allocations = 0;
void* counting_new(std::size_t size, const char* name, const char*, unsigned) {
  if (std::string(name).find("ContactModelHertzMorph") != std::string::npos) ++host_allocations;
  return ::operator new(size);
}
void counting_delete(void* v, const char*, const char*, unsigned) { ::operator delete(v); }
}  // namespace

TEST_CASE("clone allocates through the host allocator (NEWC), copy copies properties") {
  const ContactModelMechanical& prototype = pfc_prototype();  // made before counting starts
  const auto previous = cmodels3d::ContactModel::setAllocFunctions({counting_new, counting_delete});
  host_allocations = 0;
  ModelPtr source(prototype.clone());
  pfc_set(*source, "hm_emod1", 2.5e9);
  pfc_set(*source, "hm_conv", QString("hertz"));
  ModelPtr copy(source->clone());
  copy->copy(source.get());
  cmodels3d::ContactModel::setAllocFunctions(previous);
  CHECK(host_allocations == 2);
  CHECK(pfc_number(*copy, "hm_emod1") == 2.5e9);
  CHECK(copy->getProperty(pfc_index(*copy, "hm_conv")).toString().toStdString() == "hertz");
}

TEST_CASE("bad property values throw ::Exception naming the property, model unchanged") {
  ModelPtr model(pfc_prototype().clone());
  pfc_set(*model, "hm_poiss1", 0.25);
  const auto message = [&](const char* name, const QVariant& v) -> std::string {
    try {
      pfc_set(*model, name, v);
    } catch (const ::Exception& e) {
      return e.what();
    }
    return "no exception";
  };
  const std::string poisson = message("hm_poiss1", 0.7);
  CHECK_THAT(poisson, Catch::Contains("hm_poiss1") && Catch::Contains("poisson_ratio_1") && Catch::Contains("0.7"));
  CHECK(pfc_number(*model, "hm_poiss1") == 0.25);
  CHECK_THAT(message("hm_emod1", QString("stiff")), Catch::Contains("hm_emod1"));
  CHECK_THAT(message("hm_conv", QString("roundish")), Catch::Contains("hm_conv") && Catch::Contains("roundish"));
  CHECK_THAT(message("dp_mode", 2.5), Catch::Contains("dp_mode"));
  CHECK_THAT(message("hm_fn", 1.0), Catch::Contains("hm_fn") && Catch::Contains("read-only"));
  CHECK_THROWS_AS(model->getProperty(99), ::Exception);
  // The native model's errors during a step come through as ::Exception too.
  TwoParticles pair(ten_particles()[2]);
  ContactModelMechanical* m = pair.contact.setModelFrom(pfc_prototype());
  pair.pfc_state(DVect(0.0), true);
  REQUIRE_NOTHROW(m->validate(&pair.state, kDt));
  pair.contact.position = pair.body1.position;  // at end 1's centre: no ray to project along
  pair.contact.gap = -1e-6;
  pair.pfc_state(DVect(-1e-8, 0, 0), false);
  CHECK_THROWS_WITH(m->forceDisplacementLaw(&pair.state, kDt), Catch::Contains("centre of end 1"));
  pair.place(std::nan(""), 0.0);
  pair.pfc_state(DVect(0.0), false);
  CHECK_THROWS_AS(m->forceDisplacementLaw(&pair.state, kDt), ::Exception);
}

TEST_CASE("inheritance from the pieces' surface properties") {
  TwoParticles pair(ten_particles()[2]);
  pair.piece1.setProperty("fric", 0.4);
  pair.piece2.setProperty("fric", 0.25);
  pair.piece2.setProperty("hm_emod", 3.0e9);
  ContactModelMechanical* m = pair.contact.setModelFrom(pfc_prototype());
  for (const char* name : {"hm_emod1", "hm_poiss2", "fric", "hm_omega1", "hm_sindex2", "hm_de1"}) {
    INFO(name);
    CHECK(m->supportsInheritance(pfc_index(*m, name)));
    CHECK(m->getInheritance(pfc_index(*m, name)));
  }
  CHECK_FALSE(m->supportsInheritance(pfc_index(*m, "dp_nratio")));
  pair.pfc_state(DVect(0.0), true);
  m->validate(&pair.state, kDt);
  CHECK(pfc_number(*m, "fric") == 0.25);  // the minimum of the ends
  CHECK(pfc_number(*m, "hm_emod1") == kYoung);
  CHECK(pfc_number(*m, "hm_emod2") == 3.0e9);
  CHECK(pfc_number(*m, "hm_de2") == pair.shape.diameter);
  // A piece's property changes: PFC calls endPropertyUpdated with its name (any case).
  pair.piece1.setProperty("hm_emod", 5.0e9);
  CHECK(m->endPropertyUpdated("HM_EMOD", &pair.contact));  // a stiffness changed: new timestep
  CHECK(pfc_number(*m, "hm_emod1") == 5.0e9);
  pair.piece2.setProperty("fric", 0.1);
  CHECK_FALSE(m->endPropertyUpdated("fric", &pair.contact));  // friction: no timestep change
  CHECK(pfc_number(*m, "fric") == 0.1);
  CHECK_FALSE(m->endPropertyUpdated("unrelated", &pair.contact));
  // Inheritance off: the contact keeps its own value.
  m->setInheritance(pfc_index(*m, "fric"), false);
  CHECK_FALSE(m->getInheritance(pfc_index(*m, "fric")));
  pair.piece2.setProperty("fric", 0.05);
  m->endPropertyUpdated("fric", &pair.contact);
  m->validate(&pair.state, kDt);
  CHECK(pfc_number(*m, "fric") == 0.1);
  // A bad surface value is refused with the property, the surface property and the end.
  pair.piece2.setProperty("hm_poiss", 0.9);
  CHECK_THROWS_WITH(m->validate(&pair.state, kDt), Catch::Contains("hm_poiss2") && Catch::Contains("end 2"));
}

// The central check: the two-particle sequence for all ten particles, fed identically to the
// native plugin (through its own interface) and to the adapter (through the fake PFC host).
namespace {
void two_particle_sequence(const Shape& shape, const Eigen::Quaterniond& orientation) {
  static const hertzmorph::host::ModelPtr native_prototype = native_library().create_instance();
  {
    INFO(shape.name);
    TwoParticles pair(shape, orientation);
    // The native contact: every property set through the native interface.
    hertzmorph::host::ModelPtr nat = hertzmorph::host::make_contact_model(*native_prototype);
    for (const char* e : {"young_modulus_1", "young_modulus_2"}) native_set(*nat, e, kYoung);
    for (const char* p : {"poisson_ratio_1", "poisson_ratio_2"}) native_set(*nat, p, kPoisson);
    native_set(*nat, "friction", 0.0);
    native_set(*nat, "aspect_ratio_1", shape.omega);
    native_set(*nat, "aspect_ratio_2", shape.omega);
    native_set(*nat, "sphericity_1", shape.sphericity);
    native_set(*nat, "sphericity_2", shape.sphericity);
    native_set(*nat, "equivalent_diameter_1", shape.diameter);
    native_set(*nat, "equivalent_diameter_2", shape.diameter);
    native_set(*nat, "normal_damping_ratio", kDamping);
    native_set(*nat, "shear_damping_ratio", kDamping);
    // The PFC contact: clone + copy of the prototype, material and shape inherited from the
    // pieces at validate (creation), the dashpots set as properties, which ask for validate.
    ContactModelMechanical* pfc = pair.contact.setModelFrom(pfc_prototype());
    pair.pfc_state(DVect(0.0), false);
    native::ContactState s0 = pair.native_state(DVect(0.0), false);
    CHECK(pfc->validate(&pair.state, kDt) == nat->validate(s0, kDt));
    CHECK(pfc_set(*pfc, "dp_nratio", kDamping));
    CHECK(pfc_set(*pfc, "dp_sratio", kDamping));
    CHECK(pfc->validate(&pair.state, kDt));
    CHECK(pfc->getEnergyActivated());

    const auto compare = [&](int step) {
      INFO("step " << step);
      const DVect f = pfc->getForce(&pair.contact);
      const Eigen::Vector3d g = nat->getForce();
      REQUIRE(close(f.x(), g.x()));
      REQUIRE(close(f.y(), g.y()));
      REQUIRE(close(f.z(), g.z()));
      const DVect2 k = pfc->getEffectiveTranslationalStiffness();
      REQUIRE(close(k.x(), nat->getEffectiveTranslationalStiffness().normal));
      REQUIRE(close(k.y(), nat->getEffectiveTranslationalStiffness().shear));
      REQUIRE(pfc->isSliding() == std::get<bool>(nat->getProperty(native_index(*nat, "slip"))));
    };
    // Normal approach from gap 0 to overlap 5 um at 1 m/s (500 steps of 1e-8 s).
    const int normal_steps = 500;
    double gap = 0.0;
    for (int i = 1; i <= normal_steps; ++i) {
      const double next = -1.0 * kDt * i;
      const DVect du(next - gap, 0.0, 0.0);
      gap = next;
      pair.place(gap, 0.0);
      pair.pfc_state(du, i == 1);
      native::ContactState s = pair.native_state(du, i == 1);
      REQUIRE(pfc->forceDisplacementLaw(&pair.state, kDt) == nat->forceDisplacementLaw(s, kDt));
      compare(i);
    }
    // Eq 15 (paper convention) by hand for P3, at the tips: 1/R_m = (c/a^2 + c/b^2)/2 (Eq 13 with
    // both ends' tip curvatures c/a^2, c/b^2), E_e = E / (2 (1 - nu^2)) (Eq 14),
    // F_H = 4/3 E_e sqrt(R_m) delta^1.5.
    if (shape.name == "P3") {
      const Axes e = semi_axes(shape);
      const double r_m = 2.0 / (e.c / (e.a * e.a) + e.c / (e.b * e.b));
      const double e_e = kYoung / (2.0 * (1.0 - kPoisson * kPoisson));
      const double delta = -gap;
      const double f_h = 4.0 / 3.0 * e_e * std::sqrt(r_m) * std::pow(delta, 1.5);
      CHECK(delta == Approx(5e-6).epsilon(1e-12));
      CHECK(close(pfc_number(*pfc, "hm_rm"), r_m, 1e-12));
      CHECK(close(pfc_number(*pfc, "hm_fh"), f_h, 1e-12));
      CHECK(f_h == Approx(2.8959).epsilon(1e-4));  // docs/model.md's table
    }
    // Friction 0.3 from now on: set on the pieces (PFC tells the model through
    // endPropertyUpdated), and on the native model as a property.
    pair.piece1.setProperty("fric", kFriction);
    pair.piece2.setProperty("fric", kFriction);
    CHECK_FALSE(pfc->endPropertyUpdated("fric", &pair.contact));
    native_set(*nat, "friction", kFriction);
    // Tangential displacement 0.5 um at 0.5 m/s along e2 (100 steps), the normal one held.
    double x = 0.0;
    for (int i = 1; i <= 100; ++i) {
      const DVect du(0.0, 0.5 * kDt, 0.0);
      x += du.y();
      pair.place(gap, x);
      pair.pfc_state(du, false);
      native::ContactState s = pair.native_state(du, false);
      REQUIRE(pfc->forceDisplacementLaw(&pair.state, kDt) == nat->forceDisplacementLaw(s, kDt));
      compare(normal_steps + i);
    }
    CHECK(pfc->getForce(&pair.contact).y() < 0.0);  // the shear force resists the displacement
    for (uint i = 1; i <= 3; ++i) CHECK(close(pfc->getEnergy(i), nat->getEnergy(i)));
  }
}
}  // namespace

TEST_CASE("two-particle sequence: adapter and native plugin agree to 1e-12 for P1-P5, S1-S5") {
  for (const Shape& shape : ten_particles()) two_particle_sequence(shape, Eigen::Quaterniond::Identity());
}

// The same with both bodies turned (the pair's axis oblique in global axes): the adapter takes the
// contact point into each body frame through getPosition/getOrient; the native side gets the
// points from the test's own rotation matrix.
TEST_CASE("two-particle sequence with turned bodies: body frames through IBody::getOrient") {
  const Eigen::Quaterniond q(0.9, 0.2, -0.3, 0.25);
  for (const Shape& shape : ten_particles())
    if (shape.name == "P3" || shape.name == "P5" || shape.name == "S1") two_particle_sequence(shape, q);
}

namespace {
// A PFC contact of P3 after the whole two-particle sequence (friction 0.3, dashpots).
struct ShearedContact {
  ShearedContact() : pair(ten_particles()[2]) {
    pair.piece1.setProperty("fric", kFriction);
    pair.piece2.setProperty("fric", kFriction);
    model = pair.contact.setModelFrom(pfc_prototype());
    pfc_set(*model, "dp_nratio", kDamping);
    pfc_set(*model, "dp_sratio", kDamping);
    pair.pfc_state(DVect(0.0), false);
    model->validate(&pair.state, kDt);
    double gap = 0.0;
    for (int i = 1; i <= 500; ++i) step(DVect(-kDt, 0, 0), gap -= kDt, 0.0);
    for (int i = 1; i <= 40; ++i) step(DVect(0, 0.5 * kDt, 0.2 * kDt), gap, x += 0.5 * kDt);
    this->gap = gap;
  }
  void step(const DVect& du, double g, double xpos) {
    pair.place(g, xpos);
    pair.pfc_state(du, false);
    REQUIRE(model->forceDisplacementLaw(&pair.state, kDt));
  }
  TwoParticles pair;
  ContactModelMechanical* model = nullptr;
  double gap = 0.0, x = 0.0;
};
}  // namespace

TEST_CASE("propagateStateInformation: old shear turned into the new axes, added, old zeroed, energies moved") {
  ShearedContact old;
  const DVect old_force = old.model->getForce(&old.pair.contact);
  const double old_strain = old.model->getEnergy(1);
  REQUIRE(std::abs(old_force.y()) > 0.0);
  REQUIRE(std::abs(old_force.z()) > 0.0);
  REQUIRE(old_strain > 0.0);
  const DVect old_elastic = old.model->getProperty(old.model->isProperty("hm_fs")).value<DVect>();
  // The new model (a new facet's contact) with a shear force of its own.
  ModelPtr fresh(old.model->clone());
  fresh->copy(old.model);
  fresh->setForce(DVect(0.0, 0.01, -0.02), &old.pair.contact);
  // New axes: the normal turned by theta about y, the shear axes then turned by phi about it.
  const double theta = 0.3, phi = 0.7;
  const CAxes old_axes = old.pair.contact.axes;  // e1 = z, e2 = x, e3 = y
  const DVect n(std::sin(theta), 0.0, std::cos(theta));
  const DVect s(std::cos(theta), 0.0, -std::sin(theta)), t(0.0, 1.0, 0.0);  // z -> n turns x -> s, y -> y
  const CAxes new_axes(n, s * std::cos(phi) + t * std::sin(phi));  // e3 = n x e2 = t cos phi - s sin phi
  fresh->propagateStateInformation(old.model, old_axes, new_axes);
  // By hand: the minimal rotation z -> n takes the old shear (Fy e2 + Fz e3) to Fy s + Fz t; its
  // components on the new shear axes are (Fy cos phi + Fz sin phi, -Fy sin phi + Fz cos phi).
  const double fy = old_elastic.y(), fz = old_elastic.z();
  const DVect got = fresh->getProperty(fresh->isProperty("hm_fs")).value<DVect>();
  CHECK(got.y() == Approx(0.01 + fy * std::cos(phi) + fz * std::sin(phi)).epsilon(1e-12));
  CHECK(got.z() == Approx(-0.02 - fy * std::sin(phi) + fz * std::cos(phi)).epsilon(1e-12));
  // The old model's shear is zeroed (elastic and dashpot), its energies moved to the new one.
  const DVect old_after = old.model->getForce(&old.pair.contact);
  CHECK(old_after.y() == 0.0);
  CHECK(old_after.z() == 0.0);
  CHECK(old.model->getEnergy(1) == 0.0);
  CHECK(fresh->getEnergyActivated());
  CHECK(fresh->getEnergy(1) == Approx(old_strain).epsilon(1e-15));
}

TEST_CASE("archive and restore through ArchiveStream: the same forces after") {
  ShearedContact a;
  const QByteArray record = save_record(*a.model);
  // The record: the tag "HMMF", format 1, the payload's length, the payload, its checksum.
  REQUIRE(record.size() > 24);
  CHECK(record.left(4) == QByteArray("HMMF"));
  CHECK(record.mid(4, 4) == QByteArray("\x01\x00\x00\x00", 4));
  quint64 length = 0;
  for (int i = 0; i < 8; ++i) length |= quint64(static_cast<unsigned char>(record[8 + i])) << (8 * i);
  CHECK(length + 24 == static_cast<quint64>(record.size()));
  ModelPtr restored(pfc_prototype().clone());
  restore_record(*restored, record);
  CHECK(restored->getEnergyActivated());
  for (const char* name : {"hm_emod1", "hm_poiss2", "fric", "dp_nratio", "hm_de1", "hm_omega2"})
    CHECK(pfc_number(*restored, name) == pfc_number(*a.model, name));
  CHECK(restored->getEffectiveTranslationalStiffness() == a.model->getEffectiveTranslationalStiffness());
  // One more step of both from the same state: identical forces (the shear history came back).
  const DVect du(-0.1 * kDt, 0.3 * kDt, -0.1 * kDt);
  a.pair.place(a.gap - 0.1 * kDt, a.x + 0.3 * kDt);
  a.pair.pfc_state(du, false);
  REQUIRE(a.model->forceDisplacementLaw(&a.pair.state, kDt));
  REQUIRE(restored->forceDisplacementLaw(&a.pair.state, kDt));
  const DVect f1 = a.model->getForce(&a.pair.contact), f2 = restored->getForce(&a.pair.contact);
  CHECK(f1 == f2);
  CHECK(std::abs(f1.y()) > 0.0);
}

TEST_CASE("a damaged or foreign archive is refused with ::Exception, the model unchanged") {
  ShearedContact a;
  const QByteArray record = save_record(*a.model);
  const auto refusal = [](const QByteArray& bytes) -> std::string {
    ModelPtr victim(pfc_prototype().clone());
    pfc_set(*victim, "hm_emod1", 1.25e9);
    try {
      restore_record(*victim, bytes);
    } catch (const ::Exception& e) {
      // Refused before anything changed.
      CHECK(pfc_number(*victim, "hm_emod1") == 1.25e9);
      CHECK_FALSE(victim->getEnergyActivated());
      return e.what();
    } catch (const std::exception& e) {
      return std::string("not ::Exception: ") + e.what();
    }
    return "accepted";
  };
  // Cut anywhere: in the header, the payload, the checksum.
  for (int cut : {0, 3, 15, 16, 40, record.size() / 2, record.size() - 9, record.size() - 1}) {
    INFO("cut at " << cut << " of " << record.size());
    CHECK_THAT(refusal(record.left(cut)), Catch::Contains("hertzmorph: damaged archive: it ends inside"));
  }
  // A byte of the payload changed: the checksum.
  QByteArray flipped = record;
  flipped[30] = static_cast<char>(flipped[30] ^ 0x10);
  CHECK_THAT(refusal(flipped), Catch::Contains("checksum"));
  // Another model's record (raw doubles, as the SDK's operator& writes them).
  QByteArray foreign;
  for (double d : {1.0e10, 0.3, 0.25, 2.5e-6}) foreign.append(reinterpret_cast<const char*>(&d), sizeof d);
  CHECK_THAT(refusal(foreign), Catch::Contains("no hertzmorph contact here"));
  // A later format; a length beyond the range (never allocated, never read).
  QByteArray later = record;
  later[4] = 2;
  CHECK_THAT(refusal(later), Catch::Contains("archive format 2 is unknown") && Catch::Contains("reads format 1"));
  QByteArray huge = record;
  huge[15] = 0x40;
  CHECK_THAT(refusal(huge), Catch::Contains("payload length") && Catch::Contains("out of range"));
  // The intact record is accepted.
  CHECK(refusal(record) == "accepted");
}

TEST_CASE("ArchiveStream's raw-bytes operator& is never used on a class: the adapter writes bytes") {
  // Two saves of the same contact in two models give the same bytes (no pointer inside).
  ShearedContact a;
  ModelPtr copy(pfc_prototype().clone());
  restore_record(*copy, save_record(*a.model));
  CHECK(save_record(*copy) == save_record(*a.model));
  // And a String through the stream throws, as the SDK's overload does.
  ArchiveStream stream(16, ArchiveStream::Save);
  String text = L"x";
  CHECK_THROWS_AS(stream & text, ::Exception);
}

namespace {
// The arguments of a queued FISH call: the contact's IThing, then the integers.
void check_call(const FishCallList::Call& call, const Contact& contact, int slot, int flag) {
  CHECK(call.slot == slot);
  CHECK(call.contact == &contact);
  REQUIRE(call.arguments.size() == (flag < 0 ? 1u : 2u));
  CHECK(call.arguments[0].toPoint() == contact.getIThing());
  if (flag >= 0) {
    CHECK(call.arguments[1].isInt());
    CHECK(call.arguments[1].toInt() == flag);
  }
}
}  // namespace

TEST_CASE("FISH callback events: contact_activated and slip_change through the slots setEventVal sets") {
  ModelPtr prototype(pfc_prototype().clone());
  prototype->copy(&pfc_prototype());
  CHECK(prototype->getFishCallEvents().toStdString() == "contact_activated,slip_change");
  FishCallList& calls = program().fishCalls;
  calls.calls.clear();
  {  // No callback registered: nothing queued.
    ShearedContact quiet;
    CHECK(calls.calls.empty());
  }
  // The host registers callbacks: slot 0 (contact_activated) -> 7, slot 1 (slip_change) -> 3;
  // a contact's model is a clone + copy() of the prototype, which copies the slots.
  prototype->setEventVal(0, 7);
  prototype->setEventVal(1, 3);
  TwoParticles pair(ten_particles()[2]);
  pair.piece1.setProperty("fric", kFriction);
  pair.piece2.setProperty("fric", kFriction);
  ContactModelMechanical* m = pair.contact.setModelFrom(*prototype);
  pair.pfc_state(DVect(0.0), false);
  m->validate(&pair.state, kDt);
  double gap = 0.0;
  for (int i = 1; i <= 200; ++i) {
    pair.place(gap -= kDt, 0.0);
    pair.pfc_state(DVect(-kDt, 0, 0), i == 1);
    REQUIRE(m->forceDisplacementLaw(&pair.state, kDt));
    if (i == 1) {
      REQUIRE(calls.calls.size() == 1);
      check_call(calls.calls[0], pair.contact, 7, -1);
    }
  }
  CHECK(calls.calls.size() == 1);  // activated once
  // Shear until it slips: one slip_change with 0 (slip starts), none while it keeps slipping.
  double x = 0.0;
  int steps = 0;
  while (!m->isSliding() && steps < 10000) {
    pair.place(gap, x += 2 * kDt);
    pair.pfc_state(DVect(0, 2 * kDt, 0), false);
    REQUIRE(m->forceDisplacementLaw(&pair.state, kDt));
    ++steps;
  }
  REQUIRE(m->isSliding());
  REQUIRE(calls.calls.size() == 2);
  check_call(calls.calls[1], pair.contact, 3, 0);
  for (int i = 0; i < 5; ++i) {
    pair.place(gap, x += 2 * kDt);
    pair.pfc_state(DVect(0, 2 * kDt, 0), false);
    REQUIRE(m->forceDisplacementLaw(&pair.state, kDt));
  }
  CHECK(m->isSliding());
  CHECK(calls.calls.size() == 2);
  // Back the other way: the shear force falls below the limit, slip ends: slip_change with 1.
  pair.place(gap, x -= 2 * kDt);
  pair.pfc_state(DVect(0, -2 * kDt, 0), false);
  REQUIRE(m->forceDisplacementLaw(&pair.state, kDt));
  CHECK_FALSE(m->isSliding());
  REQUIRE(calls.calls.size() == 3);
  check_call(calls.calls[2], pair.contact, 3, 1);
  calls.calls.clear();
}

TEST_CASE("an end without a body is in global axes (the identity), an untracked orientation is refused") {
  // The same contact twice: end 1 a body at the origin with the identity orientation, and end 1
  // a piece without a body at the same place: the same forces, bit for bit.
  const Shape p3 = ten_particles()[2];
  TwoParticles with_body(p3), without_body(p3);
  without_body.piece1.detached = true;
  ContactModelMechanical* a = with_body.contact.setModelFrom(pfc_prototype());
  ContactModelMechanical* b = without_body.contact.setModelFrom(pfc_prototype());
  for (TwoParticles* pair : {&with_body, &without_body}) {
    pair->pfc_state(DVect(0.0), false);
    pair->contact.model()->validate(&pair->state, kDt);
  }
  double gap = 0.0;
  for (int i = 1; i <= 100; ++i) {
    gap -= kDt;
    for (TwoParticles* pair : {&with_body, &without_body}) {
      pair->place(gap, 0.0);
      pair->pfc_state(DVect(-kDt, 0, 0), i == 1);
      REQUIRE_NOTHROW(pair->contact.model()->forceDisplacementLaw(&pair->state, kDt));
    }
    REQUIRE(a->getForce(&with_body.contact) == b->getForce(&without_body.contact));
  }
  CHECK(a->getForce(&with_body.contact).x() > 0.0);
  // A body whose orientation PFC does not track (the zero quaternion): the command that fixes it.
  with_body.body1.orientation = Quat();
  with_body.pfc_state(DVect(-kDt, 0, 0), false);
  CHECK_THROWS_WITH(a->forceDisplacementLaw(&with_body.state, kDt),
                    Catch::Contains("end 1") && Catch::Contains("model orientation-tracking on"));
}

TEST_CASE("getMomentOn1/2: the lever arm of the force through the contact's helpers (r x F)") {
  ShearedContact c;
  const ContactModelMechanical& m = *c.model;
  const DVect f = m.getForce(&c.pair.contact);  // local: (F_n, F_s along x, F_t along y)
  // By hand, global axes: the force on end 2 is F = (F_s, F_t, F_n); the contact point
  // r = (X/2, 0, z_c); end 1 at the origin gets -F, end 2 at (X, 0, z_2) gets F.
  const double X = c.pair.body2.position.x(), zc = c.pair.contact.position.z(), z2 = c.pair.body2.position.z();
  const DVect F(f.y(), f.z(), f.x());
  const DVect r1(0.5 * X, 0.0, zc), r2(-0.5 * X, 0.0, zc - z2);
  const DVect m1_global(-(r1.y() * F.z() - r1.z() * F.y()), -(r1.z() * F.x() - r1.x() * F.z()),
                        -(r1.x() * F.y() - r1.y() * F.x()));
  const DVect m2_global(r2.y() * F.z() - r2.z() * F.y(), r2.z() * F.x() - r2.x() * F.z(), r2.x() * F.y() - r2.y() * F.x());
  // Local components (e1 = z, e2 = x, e3 = y).
  const DAVect m1 = m.getMomentOn1(&c.pair.contact), m2 = m.getMomentOn2(&c.pair.contact);
  CHECK(m1.x() == Approx(m1_global.z()).margin(1e-15));
  CHECK(m1.y() == Approx(m1_global.x()).epsilon(1e-12));
  CHECK(m1.z() == Approx(m1_global.y()).epsilon(1e-12));
  CHECK(m2.x() == Approx(m2_global.z()).margin(1e-15));
  CHECK(m2.y() == Approx(m2_global.x()).epsilon(1e-12));
  CHECK(m2.z() == Approx(m2_global.y()).epsilon(1e-12));
  CHECK(std::abs(m1.y()) > 0.0);
  // The global force property: the local force through the contact's local system.
  const DVect g = m.getProperty(m.isProperty("hm_gforce"), &c.pair.contact).value<DVect>();
  CHECK(g.x() == f.y());
  CHECK(g.y() == f.z());
  CHECK(g.z() == f.x());
}

TEST_CASE("solve elastic (canFail_ false): no slip, friction kept") {
  ShearedContact c;
  const double fn = pfc_number(*c.model, "hm_fh");
  for (int i = 0; i < 400; ++i) {
    c.pair.place(c.gap, c.x += 5 * kDt);
    c.pair.pfc_state(DVect(0.0, 5 * kDt, 0.0), false);
    c.pair.state.canFail_ = false;
    REQUIRE(c.model->forceDisplacementLaw(&c.pair.state, kDt));
  }
  const DVect fs = c.model->getProperty(c.model->isProperty("hm_fs")).value<DVect>();
  CHECK(std::hypot(fs.y(), fs.z()) > 1.5 * kFriction * fn);  // beyond the Coulomb limit
  CHECK_FALSE(c.model->isSliding());
  CHECK(pfc_number(*c.model, "fric") == kFriction);
  // canFail_ back on: the next step slips to the limit.
  c.pair.pfc_state(DVect(0.0, kDt, 0.0), false);
  c.pair.state.canFail_ = true;
  REQUIRE(c.model->forceDisplacementLaw(&c.pair.state, kDt));
  CHECK(c.model->isSliding());
  const DVect capped = c.model->getProperty(c.model->isProperty("hm_fs")).value<DVect>();
  CHECK(std::hypot(capped.y(), capped.z()) == Approx(kFriction * pfc_number(*c.model, "hm_fh")).epsilon(1e-12));
}

TEST_CASE("energies only once tracking is on, activity distance, setNonForcePropsFrom, setForce, reset") {
  ModelPtr m(pfc_prototype().clone());
  CHECK_FALSE(m->getEnergyActivated());
  m->setEnergy(1, 5.0);  // no storage yet: ignored
  CHECK(m->getEnergy(1) == 0.0);
  m->activateEnergy();
  CHECK(m->getEnergyActivated());
  CHECK_FALSE(m->getEnergyAccumulate(1));
  CHECK(m->getEnergyAccumulate(2));
  CHECK(m->getEnergyAccumulate(3));
  m->setEnergy(2, 1.5);
  CHECK(m->getEnergy(2) == 1.5);
  pfc_set(*m, "rgap", 2e-6);
  // Through either interface (the name is in both, as in the SDK).
  CHECK(static_cast<const IContactModelMechanical&>(*m).getActivityDistance() == 2e-6);
  CHECK(static_cast<const IContactModel&>(*m).getActivityDistance() == 2e-6);
  CHECK(m->checkActivity(1e-6));
  CHECK_FALSE(m->checkActivity(3e-6));
  ShearedContact c;
  // setNonForcePropsFrom: the other model's properties, our forces.
  ModelPtr other(pfc_prototype().clone());
  pfc_set(*other, "hm_emod1", 4.0e9);
  const DVect before = c.model->getForce(&c.pair.contact);
  c.model->setNonForcePropsFrom(other.get());
  CHECK(pfc_number(*c.model, "hm_emod1") == 4.0e9);
  CHECK(c.model->getForce(&c.pair.contact) == before);
  // setForce(DVect, IContact*): a step at the same gap with no motion gives that force back.
  c.model->copy(&pfc_prototype());
  c.pair.pfc_state(DVect(0.0), false);
  c.model->validate(&c.pair.state, kDt);
  c.model->setForce(DVect(2.0, 0.1, -0.05), &c.pair.contact);
  REQUIRE(c.model->forceDisplacementLaw(&c.pair.state, kDt));
  const DVect set = c.model->getForce(&c.pair.contact);
  CHECK(set.x() == Approx(2.0).epsilon(1e-12));
  CHECK(set.y() == Approx(0.1).epsilon(1e-12));
  CHECK(set.z() == Approx(-0.05).epsilon(1e-12));
  c.model->resetForcesAndMoments();
  const DVect zero = c.model->getForce(&c.pair.contact);
  CHECK(zero == DVect(0.0));
}

TEST_CASE("validate after a property change: effective stiffness at the current gap, history untouched") {
  ShearedContact c;
  const DVect2 stepped = c.model->getEffectiveTranslationalStiffness();
  const DVect force = c.model->getForce(&c.pair.contact);
  REQUIRE(stepped.x() > 0.0);
  REQUIRE(stepped.y() > 0.0);
  CHECK(pfc_set(*c.model, "dp_nratio", kDamping));  // same value: still asks for validate
  c.pair.pfc_state(DVect(0.0), false);
  CHECK(c.model->validate(&c.pair.state, kDt));
  // The scratch evaluation at the same gap gives the last step's stiffness; the force is unchanged.
  CHECK(c.model->getEffectiveTranslationalStiffness().x() == Approx(stepped.x()).epsilon(1e-12));
  CHECK(c.model->getEffectiveTranslationalStiffness().y() == Approx(stepped.y()).epsilon(1e-12));
  CHECK(c.model->getForce(&c.pair.contact) == force);
}
