// Save and restore across processes, as PFC's `model save` / `model restore` do: the adapter's
// contacts run through the fake PFC host, are saved mid-run into a file (each model's
// archive() into an ArchiveStream, its bytes into the file), and a fresh process restores them
// into fresh models and continues; its results must equal an uninterrupted run's bit for bit.
//   pfc_archive_process uninterrupted OUT   steps 1..600, writes steps 551..600 to OUT
//   pfc_archive_process save FILE           steps 1..550, saves the two contacts to FILE
//   pfc_archive_process restore FILE OUT    restores FILE, writes steps 551..600 to OUT
// Two contacts: (A) the two-particle sequence of two P3 ellipsoids tip to tip (approach at
// 1 m/s to 5 um, then 0.5 m/s tangential, friction 0.3, Table 1 dashpots, dt 1e-8 s); (B) a
// pebble of a turned P3 clump (its centroid off the origin) against a ball without a shape,
// approaching along the clump's c axis and sliding along its a axis (slipping before the save). Every double is written
// as a hexadecimal float (%a), so that equal text is equal bits.
#include <QtCore/QDataStream>
#include <QtCore/QFile>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "fake_pfc_host.h"

using namespace fakepfc;

namespace {

constexpr double kDt = 1e-8, kYoung = 1.0e10, kPoisson = 0.3, kFriction = 0.3, kDamping = 0.02, kDensity = 2500.0;
constexpr int kSaveAfter = 550, kSteps = 600;
constexpr quint32 kFileTag = 0x46414b45;  // the fake host's save file

struct P3 {
  double omega, sphericity, diameter, a, b, c;
};

P3 load_p3() {
  std::ifstream in(HERTZMORPH_TEST_DATA_DIR "/shapes.json");
  if (!in) throw std::runtime_error("cannot read data/shapes.json");
  const nlohmann::json p = nlohmann::json::parse(in).at("particles").at("P3");
  P3 s{p.at("aspect_ratio").get<double>(), p.at("sphericity").get<double>(), p.at("equivalent_diameter").get<double>(), 0, 0, 0};
  s.c = std::cbrt(s.diameter * s.diameter * s.diameter / (8.0 * s.sphericity));  // Eq 5
  s.a = s.omega * s.c;
  s.b = s.sphericity / s.omega * s.c;
  return s;
}

void set_material(Piece& p, double friction) {
  p.setProperty("hm_emod", kYoung);
  p.setProperty("hm_poiss", kPoisson);
  p.setProperty("fric", friction);
}
void set_shape(Piece& p, const P3& s) {
  p.setProperty("hm_omega", s.omega);
  p.setProperty("hm_sindex", s.sphericity);
  p.setProperty("hm_de", s.diameter);
}

// One contact of the fake host, placed each step by a function of the step number.
struct Pair {
  Pair() : piece1(&body1), piece2(&body2), contact(&piece1, &piece2), state(&contact) {}
  Body body1, body2;
  Piece piece1, piece2;
  Contact contact;
  State state;
  double mass = 0.0;
};

struct Scenario {
  explicit Scenario(const ContactModelMechanical& prototype, bool fresh_models) : s(load_p3()) {
    // (A) two P3 ellipsoids along global z, end 1 at the origin.
    for (Piece* p : {&a.piece1, &a.piece2}) {
      set_material(*p, kFriction);
      set_shape(*p, s);
    }
    a.contact.axes = CAxes(DVect(0, 0, 1), DVect(1, 0, 0));
    a.contact.curvature1 = a.contact.curvature2 = DVect2(2.0 / s.a, 2.0 / s.a);
    // (B) end 1: a pebble of a turned P3 clump; end 2: a ball of radius 1 mm without a shape.
    q = Eigen::Quaterniond(0.9, 0.2, -0.3, 0.25).normalized();
    b.body1.position = DVect(0.01, 0.02, 0.03);
    b.body1.orientation = Quat(q.w(), q.x(), q.y(), q.z());
    set_material(b.piece1, kFriction);
    set_shape(b.piece1, s);
    set_material(b.piece2, kFriction);
    b.contact.axes = CAxes(global({0, 0, 1}), global({1, 0, 0}));
    b.contact.curvature1 = DVect2(2.0 / s.a, 2.0 / s.a);
    b.contact.curvature2 = DVect2(1.0 / kBall, 1.0 / kBall);
    const double mass = kDensity * M_PI * s.diameter * s.diameter * s.diameter / 6.0;
    a.mass = 0.5 * mass;
    b.mass = mass * (kDensity * 4.0 / 3.0 * M_PI * kBall * kBall * kBall) / (mass + kDensity * 4.0 / 3.0 * M_PI * kBall * kBall * kBall);
    for (Pair* p : {&a, &b}) {
      ContactModelMechanical* m = p->contact.setModelFrom(prototype);
      if (fresh_models) {
        m->setProperty(static_cast<uint>(m->isProperty("dp_nratio")), kDamping);
        m->setProperty(static_cast<uint>(m->isProperty("dp_sratio")), kDamping);
      }
    }
  }
  DVect global(const Eigen::Vector3d& v) const {
    const Eigen::Vector3d g = q * v;
    return b.body1.position + DVect(g.x(), g.y(), g.z());
  }
  DVect direction(const Eigen::Vector3d& v) const {
    const Eigen::Vector3d g = q * v;
    return DVect(g.x(), g.y(), g.z());
  }
  // Gap and tangential offset at step i: approach to 5 um over 500 steps, then sideways at
  // 0.5 m/s (A, the article's sequence: elastic) or 5 m/s (B: slipping from step 530 on).
  static double gap_at(int i) { return -kDt * std::min(i, 500); }
  static double x_at(int i, double speed) { return speed * kDt * std::max(0, i - 500); }
  static double speed(const Pair& p, const Scenario& sc) { return &p == &sc.a ? 0.5 : 5.0; }
  void place(int i) {
    const double gap = gap_at(i), x = x_at(i, 0.5), xb = x_at(i, 5.0);
    a.contact.gap = gap;
    a.body2.position = DVect(x, 0.0, 2.0 * s.c + gap);
    a.contact.position = DVect(0.5 * x, 0.0, s.c + 0.5 * gap);
    b.contact.gap = gap;
    b.contact.position = global({0.5 * xb, 0.0, s.c + 0.5 * gap});
    b.body2.position = global({xb, 0.0, s.c + gap + kBall});
  }
  void state(Pair& p, int i, bool first) {
    p.state.refresh();
    const double v = speed(p, *this);
    p.state.relativeTranslationalIncrement_ = DVect(gap_at(i) - gap_at(i - 1), x_at(i, v) - x_at(i - 1, v), 0.0);
    p.state.relativeAngularIncrement_ = DAVect(0.0);
    p.state.inertialMass_ = p.mass;
    p.state.trackEnergy_ = true;
    p.state.setActivated(first);
  }
  // PFC validates at the start of each cycle batch.
  void validate(int i) {
    place(i);
    for (Pair* p : {&a, &b}) {
      state(*p, i, false);
      p->contact.model()->validate(&p->state, kDt);
    }
  }
  void step(int i) {
    place(i);
    for (Pair* p : {&a, &b}) {
      state(*p, i, i == 1);
      if (!p->contact.model()->forceDisplacementLaw(&p->state, kDt)) throw std::runtime_error("contact not active");
    }
  }
  void write(std::FILE* out, int i) const {
    for (const Pair* p : {&a, &b}) {
      const ContactModelMechanical& m = *p->contact.model();
      const DVect f = m.getForce(&p->contact);
      const DAVect m1 = m.getMomentOn1(&p->contact), m2 = m.getMomentOn2(&p->contact);
      const DVect2 k = m.getEffectiveTranslationalStiffness();
      std::fprintf(out, "%d %c f %a %a %a m1 %a %a %a m2 %a %a %a k %a %a e %a %a %a slip %d\n", i,
                   p == &a ? 'A' : 'B', f.x(), f.y(), f.z(), m1.x(), m1.y(), m1.z(), m2.x(), m2.y(), m2.z(), k.x(),
                   k.y(), m.getEnergy(1), m.getEnergy(2), m.getEnergy(3), m.isSliding() ? 1 : 0);
    }
  }
  static constexpr double kBall = 1e-3;
  P3 s;
  Eigen::Quaterniond q;
  Pair a, b;
};

void run(Scenario& sc, int from, int to, std::FILE* out) {
  for (int i = from; i <= to; ++i) {
    sc.step(i);
    if (out != nullptr) sc.write(out, i);
  }
}

std::FILE* open_out(const char* path) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) throw std::runtime_error(std::string("cannot write ") + path);
  return f;
}

}  // namespace

int main(int argc, char** argv) try {
  const std::string mode = argc > 1 ? argv[1] : "";
  const PluginLibrary library(HERTZMORPH_TEST_PFC_PLUGIN_PATH);
  const ModelPtr prototype(library.createInstance());
  if (mode == "uninterrupted" && argc == 3) {
    Scenario sc(*prototype, true);
    sc.validate(0);
    run(sc, 1, kSaveAfter, nullptr);
    sc.validate(kSaveAfter);
    std::FILE* out = open_out(argv[2]);
    run(sc, kSaveAfter + 1, kSteps, out);
    std::fclose(out);
    return 0;
  }
  if (mode == "save" && argc == 3) {
    Scenario sc(*prototype, true);
    sc.validate(0);
    run(sc, 1, kSaveAfter, nullptr);
    QFile file(argv[2]);
    if (!file.open(QIODevice::WriteOnly)) throw std::runtime_error(std::string("cannot write ") + argv[2]);
    QDataStream ds(&file);
    ds << kFileTag << quint32(2);
    for (Pair* p : {&sc.a, &sc.b}) ds << save_record(*p->contact.model());
    return ds.status() == QDataStream::Ok ? 0 : 1;
  }
  if (mode == "restore" && argc == 4) {
    Scenario sc(*prototype, false);  // fresh models: all they hold comes from the file
    QFile file(argv[2]);
    if (!file.open(QIODevice::ReadOnly)) throw std::runtime_error(std::string("cannot read ") + argv[2]);
    QDataStream ds(&file);
    quint32 tag = 0, count = 0;
    ds >> tag >> count;
    if (tag != kFileTag || count != 2) throw std::runtime_error("not a save file of this program");
    for (Pair* p : {&sc.a, &sc.b}) {
      QByteArray record;
      ds >> record;
      restore_record(*p->contact.model(), record);
    }
    sc.validate(kSaveAfter);
    std::FILE* out = open_out(argv[3]);
    run(sc, kSaveAfter + 1, kSteps, out);
    std::fclose(out);
    return 0;
  }
  std::fprintf(stderr, "usage: %s uninterrupted OUT | save FILE | restore FILE OUT\n", argv[0]);
  return 2;
} catch (const std::exception& e) {
  std::fprintf(stderr, "pfc_archive_process: %s\n", e.what());
  return 1;
}
