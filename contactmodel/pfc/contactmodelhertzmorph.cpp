// contactmodelhertzmorph.cpp: the PFC adapter of the hertzmorph contact model (see the header
// and docs/pfc.md). Every number comes from the owned native model; this file only translates.
// One file over 600 lines on purpose: a PFC user adds exactly this file and its header to Itasca's
// plug-in project (docs/pfc.md), so the adapter is not split across sources.
#include "contactmodelhertzmorph.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph_model.h"
#include "fish/src/parameter.h"
#include "kernel/interface/iprogram.h"
#include "module/interface/ibody.h"
#include "module/interface/icontact.h"
#include "module/interface/icontactmechanical.h"
#include "module/interface/ifishcalllist.h"
#include "module/interface/ipiece.h"
#include "module/interface/ipiecemechanical.h"
#include "version.txt"

namespace cmodelsxd {
namespace {

using hertzmorph::plugin::HertzMorphModel;
using hertzmorph::plugin::PropertyValue;
using NativeModel = hertzmorph::plugin::ContactModelMechanical;

// One PFC property: its PFC name, the native property it maps onto (by name, resolved through
// getPropertyIndex), and for an inheritable one the surface property of the pieces it comes
// from and which end (1, 2; 0: both ends, the minimum, as PFC does for friction).
struct PropertyEntry {
  const char* pfc;
  const char* native;  // nullptr: computed by the adapter
  const char* surface;
  int end;
};

constexpr std::array<PropertyEntry, ContactModelHertzMorph::kwPropertyCount> kProperties = {{
    {"hm_conv", "convention", nullptr, 0},
    {"hm_emod1", "young_modulus_1", "hm_emod", 1},
    {"hm_poiss1", "poisson_ratio_1", "hm_poiss", 1},
    {"hm_emod2", "young_modulus_2", "hm_emod", 2},
    {"hm_poiss2", "poisson_ratio_2", "hm_poiss", 2},
    {"fric", "friction", "fric", 0},
    {"dp_nratio", "normal_damping_ratio", nullptr, 0},
    {"dp_sratio", "shear_damping_ratio", nullptr, 0},
    {"dp_mode", "dashpot_mode", nullptr, 0},
    {"rgap", "reference_gap", nullptr, 0},
    {"hm_omega1", "aspect_ratio_1", "hm_omega", 1},
    {"hm_sindex1", "sphericity_1", "hm_sindex", 1},
    {"hm_de1", "equivalent_diameter_1", "hm_de", 1},
    {"hm_omega2", "aspect_ratio_2", "hm_omega", 2},
    {"hm_sindex2", "sphericity_2", "hm_sindex", 2},
    {"hm_de2", "equivalent_diameter_2", "hm_de", 2},
    {"hm_shcomb", "shear_combination", nullptr, 0},
    {"hm_force", "force", nullptr, 0},
    {"hm_fn", "normal_force", nullptr, 0},
    {"hm_fh", "hertz_force", nullptr, 0},
    {"hm_fdn", "normal_dashpot_force", nullptr, 0},
    {"hm_fs", "shear_force", nullptr, 0},
    {"hm_fsd", "shear_dashpot_force", nullptr, 0},
    {"hm_rm", "effective_radius", nullptr, 0},
    {"hm_kn", "normal_stiffness", nullptr, 0},
    {"hm_ks", "shear_stiffness", nullptr, 0},
    {"hm_overlap", "overlap", nullptr, 0},
    {"hm_slip", "slip", nullptr, 0},
    {"hm_gforce", nullptr, nullptr, 0},
}};

constexpr std::array<const char*, 3> kNativeEnergies = {"strain", "slip", "dashpot"};

const PropertyEntry& entry(uint i) {
  if (i < 1 || i > kProperties.size())
    throw Exception(QString("hertzmorph: property index %1 is unknown; valid range is [1, %2]")
                        .arg(i)
                        .arg(kProperties.size()));
  return kProperties[i - 1];
}

QString name_of(uint i) { return QString(entry(i).pfc); }

// Runs a native call; the native model's errors become ::Exception with its message.
// The context is a function returning the text, so that the hot path builds no string.
template <class C, class F>
auto forward_with(C&& context, F&& call) -> decltype(call()) {
  try {
    return call();
  } catch (const Exception&) {
    throw;
  } catch (const std::exception& error) {
    throw Exception("hertzmorph: " + QString(context()) + ": " + QString::fromStdString(error.what()));
  }
}
template <class F>
auto forward(const char* context, F&& call) -> decltype(call()) {
  return forward_with([context] { return QString(context); }, std::forward<F>(call));
}

// The native property and energy indices of the PFC ones, resolved once by NAME (so that new
// native properties do not shift the mapping) on a scratch native model; 0 where the native
// model has no such name (or the adapter computes the property itself).
struct NativeIndices {
  std::array<unsigned, kProperties.size() + 1> property{};
  std::array<unsigned, kNativeEnergies.size() + 1> energy{};
};

const NativeIndices& native_indices() {
  static const NativeIndices table = [] {
    NativeIndices t;
    HertzMorphModel* model = new HertzMorphModel();
    for (uint i = 1; i <= kProperties.size(); ++i)
      if (kProperties[i - 1].native != nullptr) t.property[i] = model->getPropertyIndex(kProperties[i - 1].native);
    const auto names = hertzmorph::plugin::split_names(model->getEnergies());
    for (uint i = 1; i <= kNativeEnergies.size(); ++i)
      for (unsigned k = 0; k < names.size(); ++k)
        if (names[k] == kNativeEnergies[i - 1]) t.energy[i] = k + 1;
    model->destroy();
    return t;
  }();
  return table;
}

unsigned native_index(uint i) {
  const PropertyEntry& e = entry(i);
  const unsigned index = native_indices().property[i];
  if (index == 0)
    throw Exception(e.native == nullptr
                        ? QString("hertzmorph: %1 is computed by the adapter, not a native property").arg(e.pfc)
                        : QString("hertzmorph: the native model has no property '%1' (PFC name %2)").arg(e.native, e.pfc));
  return index;
}

unsigned native_energy_index(uint i) {
  if (i < 1 || i > kNativeEnergies.size())
    throw Exception(QString("hertzmorph: energy index %1 is unknown; valid range is [1, 3]").arg(i));
  const unsigned index = native_indices().energy[i];
  if (index == 0) throw Exception(QString("hertzmorph: the native model has no energy '%1'").arg(kNativeEnergies[i - 1]));
  return index;
}

DVect to_dvect(const Eigen::Vector3d& v) { return DVect(v.x(), v.y(), v.z()); }
Eigen::Vector3d to_eigen(const DVect& v) { return {v.x(), v.y(), v.z()}; }

hertzmorph::plugin::LocalAxes to_native_axes(const CAxes& axes) {
  hertzmorph::plugin::LocalAxes local;
  local.normal = to_eigen(axes.e1());
  local.shear_s = to_eigen(axes.e2());
  local.shear_t = to_eigen(axes.e3());
  return local;
}

QVariant to_qvariant(const PropertyValue& value) {
  switch (value.index()) {
    case 0: return std::get<bool>(value);
    case 1: return static_cast<qlonglong>(std::get<long long>(value));
    case 2: return std::get<double>(value);
    case 3: return QString::fromStdString(std::get<std::string>(value));
    default: {
      QVariant var;
      var.setValue(to_dvect(std::get<Eigen::Vector3d>(value)));
      return var;
    }
  }
}

// A PFC value for a native property whose current value has the type `like`. PFC hands numbers
// as int or double, names as strings; anything that does not convert is refused by name.
PropertyValue from_qvariant(const QString& name, const QVariant& v, const PropertyValue& like) {
  const auto refuse = [&](const char* expected) {
    throw Exception(QString("hertzmorph: %1 expects %2, got '%3' (%4)")
                        .arg(name, expected, v.toString(), QString(v.typeName() ? v.typeName() : "invalid")));
  };
  bool ok = false;
  switch (like.index()) {
    case 1: {  // integer
      if (v.type() == QVariant::Double) {
        const double d = v.toDouble();
        if (!(std::isfinite(d) && d == std::floor(d) && std::abs(d) < 1e15)) refuse("an integer");
        return static_cast<long long>(d);
      }
      const qlonglong n = v.toLongLong(&ok);
      if (!ok || v.type() == QVariant::String || v.type() == QVariant::Bool) refuse("an integer");
      return static_cast<long long>(n);
    }
    case 2: {  // double
      const double d = v.toDouble(&ok);
      if (!ok || v.type() == QVariant::String || v.type() == QVariant::Bool) refuse("a number");
      return d;
    }
    case 3:  // string
      if (v.type() != QVariant::String) refuse("a string");
      return v.toString().toStdString();
    case 0:  // bool
      if (v.type() != QVariant::Bool) refuse("a boolean");
      return v.toBool();
    default: break;
  }
  refuse("a settable value");
  return PropertyValue{};  // not reached
}

double quat_norm(const Quat& q) { return std::sqrt(q.w() * q.w() + q.i() * q.i() + q.j() * q.j() + q.k() * q.k()); }

// Body-frame components of a global vector: the inverse rotation of the body's orientation
// (a non-zero, finite quaternion, checked by the caller). Itasca's Quat is read through its
// four components only.
DVect into_body_frame(const Quat& q, const DVect& v) {
  const double norm = quat_norm(q);
  const double w = q.w() / norm;
  const DVect u = DVect(-q.i(), -q.j(), -q.k()) / norm;  // the conjugate: global -> body
  const DVect t = (u & v) * 2.0;
  return v + t * w + (u & t);
}

// The archive's payload, little-endian whatever the machine, so that a save file reads back on
// any host: fixed-width integers, doubles by their IEEE-754 bits, byte strings length-prefixed.
class PayloadWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double d) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &d, sizeof bits);
    u64(bits);
  }
  void bytes(const std::string& b) {
    u64(b.size());
    bytes_ += b;
  }
  const std::string& data() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what PayloadWriter wrote; every read is bounded by the payload's length and a short
// payload is refused by name, never read past.
class PayloadReader {
 public:
  explicit PayloadReader(const std::string& b) : bytes_(b) {}
  std::uint8_t u8(const char* what) {
    need(1, what);
    return static_cast<std::uint8_t>(bytes_[at_++]);
  }
  std::uint32_t u32(const char* what) {
    need(4, what);
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= std::uint32_t(static_cast<std::uint8_t>(bytes_[at_++])) << (8 * i);
    return v;
  }
  std::uint64_t u64(const char* what) {
    need(8, what);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= std::uint64_t(static_cast<std::uint8_t>(bytes_[at_++])) << (8 * i);
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t bits = u64(what);
    double d = 0.0;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  std::string bytes(const char* what) {
    const std::uint64_t n = u64(what);
    need(n, what);
    std::string b = bytes_.substr(at_, static_cast<std::size_t>(n));
    at_ += static_cast<std::size_t>(n);
    return b;
  }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > bytes_.size() - at_)
      throw Exception("hertzmorph: damaged archive: %1 needs %2 bytes, %3 are left in the payload", what,
                      static_cast<qulonglong>(n), static_cast<qulonglong>(bytes_.size() - at_));
  }
  const std::string& bytes_;
  std::size_t at_ = 0;
};

// FNV-1a, 64 bits: the payload's checksum.
std::uint64_t checksum(const std::string& b) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : b) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001b3ull;
  }
  return h;
}

std::uint64_t little_endian(const char* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(static_cast<std::uint8_t>(p[i])) << (8 * i);
  return v;
}

// Bytes from the stream, at most n, in bounded chunks (a damaged length cannot make a huge
// allocation before the data is there); fewer than n: the archive is refused.
std::string read_exactly(ArchiveStream& stream, std::uint64_t n, const char* what) {
  std::string out;
  char chunk[4096];
  while (out.size() < n) {
    const std::streamsize want = static_cast<std::streamsize>(std::min<std::uint64_t>(sizeof chunk, n - out.size()));
    stream.read(chunk, want);
    const std::streamsize got = stream.gcount();
    out.append(chunk, static_cast<std::size_t>(std::max<std::streamsize>(got, 0)));
    if (got < want)
      throw Exception("hertzmorph: damaged archive: it ends inside the %1 (%2 of %3 bytes)", what,
                      static_cast<qulonglong>(out.size()), static_cast<qulonglong>(n));
  }
  return out;
}

// The largest payload a restore accepts (a contact's is a few kB).
constexpr std::uint64_t kMaxArchivePayload = 16ull << 20;

}  // namespace

int ContactModelHertzMorph::index_ = -1;

// Every inheritable property inherits by default, as Itasca's models do.
ContactModelHertzMorph::ContactModelHertzMorph() : native_(new HertzMorphModel()), inheritanceField_(0) {
  for (uint i = 1; i <= kProperties.size(); ++i)
    if (kProperties[i - 1].surface != nullptr) inheritanceField_ |= (1u << i);
}

ContactModelHertzMorph::~ContactModelHertzMorph() { native_->destroy(); }

uint ContactModelHertzMorph::getMinorVersion() const { return UPDATE_VERSION; }

void ContactModelHertzMorph::copy(const ContactModel* cm) {
  ContactModelMechanical::copy(cm);
  const auto* in = dynamic_cast<const ContactModelHertzMorph*>(cm);
  if (in == nullptr) throw Exception("hertzmorph: copy from a model that is not hertzmorph");
  forward("copy", [&] { native_->copy(*in->native_); });
  inheritanceField_ = in->inheritanceField_;
  userArea_ = in->userArea_;
  stiffnessCurrent_ = false;
}

// The save file's record of a contact: tag, format version, payload length (u32, u32, u64),
// the payload, its FNV-1a checksum (u64), all little-endian, written as bytes (never through
// ArchiveStream's raw-bytes operator&, which would store machine words and pointers). The
// payload: the inheritance bits, the energy and stiffness flags, the area, the effective
// stiffness (k_n, k_s), and the native model's archive (its JSON text: properties, shear
// history, energies). Restore checks tag, version, length and checksum before it changes
// anything, and refuses a damaged or foreign record with ::Exception.
void ContactModelHertzMorph::archive(ArchiveStream& stream) {
  if (stream.getArchiveState() == ArchiveStream::Save) {
    PayloadWriter payload;
    payload.u32(inheritanceField_);
    payload.u8(energyActivated_ ? 1 : 0);
    payload.u8(stiffnessCurrent_ ? 1 : 0);
    payload.f64(userArea_);
    payload.f64(effectiveTranslationalStiffness_.x());
    payload.f64(effectiveTranslationalStiffness_.y());
    payload.bytes(forward("archive", [&] { return native_->archive(); }));
    PayloadWriter record;
    record.u32(kArchiveTag);
    record.u32(kArchiveFormat);
    record.bytes(payload.data());
    record.u64(checksum(payload.data()));
    stream.write(record.data().data(), static_cast<std::streamsize>(record.data().size()));
    if (stream.fail()) throw Exception("hertzmorph: the archive stream refused %1 bytes", static_cast<qulonglong>(record.data().size()));
    stream.setCount(stream.getCount() + 1);
    return;
  }
  const std::string header = read_exactly(stream, 16, "hertzmorph record's header");
  const std::uint64_t tag = little_endian(header.data(), 4);
  const std::uint64_t format = little_endian(header.data() + 4, 4);
  const std::uint64_t length = little_endian(header.data() + 8, 8);
  if (tag != kArchiveTag)
    throw Exception("hertzmorph: the archive holds no hertzmorph contact here (tag 0x%1, expected 0x%2): "
                    "saved by another model or damaged",
                    QString::number(static_cast<qulonglong>(tag), 16), QString::number(kArchiveTag, 16));
  if (format != kArchiveFormat)
    throw Exception("hertzmorph: archive format %1 is unknown; this build reads format %2", static_cast<qulonglong>(format),
                    kArchiveFormat);
  if (length > kMaxArchivePayload)
    throw Exception("hertzmorph: damaged archive: payload length %1 bytes is out of range; valid range is [0, %2]",
                    static_cast<qulonglong>(length), static_cast<qulonglong>(kMaxArchivePayload));
  const std::string payload = read_exactly(stream, length, "hertzmorph payload");
  const std::string sum = read_exactly(stream, 8, "hertzmorph checksum");
  if (little_endian(sum.data(), 8) != checksum(payload))
    throw Exception("hertzmorph: damaged archive: the payload's checksum does not match");
  PayloadReader in(payload);
  const quint32 inheritance = in.u32("the inheritance bits");
  const bool energy = in.u8("the energy flag") != 0;
  const bool stiffness = in.u8("the stiffness flag") != 0;
  const double area = in.f64("the area");
  const double kn = in.f64("the normal stiffness");
  const double ks = in.f64("the shear stiffness");
  const std::string native = in.bytes("the native model's archive");
  if (in.left() != 0)
    throw Exception("hertzmorph: damaged archive: %1 bytes after the native model's archive", static_cast<qulonglong>(in.left()));
  forward("restore", [&] { native_->restore(native); });
  inheritanceField_ = inheritance;
  energyActivated_ = energy;
  stiffnessCurrent_ = stiffness;
  userArea_ = area;
  effectiveTranslationalStiffness_ = DVect2(kn, ks);
  stream.setCount(stream.getCount() + 1);
}

QString ContactModelHertzMorph::getProperties() const {
  QString list;
  for (const PropertyEntry& e : kProperties) {
    if (!list.isEmpty()) list += ',';
    list += e.pfc;
  }
  return list;
}

QVariant ContactModelHertzMorph::getProperty(uint i, const IContact* con) const {
  if (i == kwGForce) {  // the force on end 2 in global axes, through the contact's local system
    QVariant var;
    var.setValue(con ? con->getLocalSystem().toGlobal(to_dvect(native_->getForce())) : DVect(0.0));
    return var;
  }
  const unsigned index = native_index(i);
  return forward_with([i] { return "get " + name_of(i); }, [&] { return to_qvariant(native_->getProperty(index)); });
}

// Vector properties are held in the contact's local system (PFC converts them for plotting);
// hm_gforce is already global.
bool ContactModelHertzMorph::getPropertyGlobal(uint i) const {
  switch (i) {
    case kwForce:
    case kwFs:
    case kwFsd: return false;
    default: return true;
  }
}

bool ContactModelHertzMorph::setProperty(uint i, const QVariant& v, IContact*) {
  if (getPropertyReadOnly(i)) throw Exception("hertzmorph: " + name_of(i) + " is read-only; it cannot be set");
  const unsigned index = native_index(i);
  stiffnessCurrent_ = false;
  return forward_with([i] { return "property " + name_of(i) + " (" + entry(i).native + ")"; }, [&] {
    const PropertyValue value = from_qvariant(name_of(i), v, native_->getProperty(index));
    return native_->setProperty(index, value);
  });
}

bool ContactModelHertzMorph::getPropertyReadOnly(uint i) const { return entry(i).native == nullptr || i >= kwForce; }

bool ContactModelHertzMorph::supportsInheritance(uint i) const { return entry(i).surface != nullptr; }

bool ContactModelHertzMorph::getInheritance(uint i) const {
  return supportsInheritance(i) && (inheritanceField_ & (1u << i)) != 0;
}

void ContactModelHertzMorph::setInheritance(uint i, bool b) {
  if (!supportsInheritance(i)) {
    if (b) throw Exception("hertzmorph: " + name_of(i) + " cannot be inherited from the pieces");
    return;
  }
  if (b) inheritanceField_ |= (1u << i);
  else inheritanceField_ &= ~(1u << i);
}

// Pull the inheritable properties from the two pieces' surface properties: each end's E, nu and
// shape from its own piece, friction as the minimum of the two (PFC's rule). A piece without the
// surface property leaves the contact's value as it is. onlySurfaceName: restrict to one name
// (endPropertyUpdated). Returns true when a property the timestep depends on changed.
bool ContactModelHertzMorph::updateInherited(const IContactMechanical* c, const QString& onlySurfaceName) {
  if (c == nullptr) return false;
  bool timestep = false;
  for (uint i = 1; i <= kProperties.size(); ++i) {
    const PropertyEntry& e = kProperties[i - 1];
    if (e.surface == nullptr || !getInheritance(i)) continue;
    if (!onlySurfaceName.isEmpty() && onlySurfaceName.compare(e.surface, Qt::CaseInsensitive) != 0) continue;
    double value = 0.0;
    if (e.end == 0) {
      const QVariant v1 = c->getEnd1()->getProperty(e.surface);
      const QVariant v2 = c->getEnd2()->getProperty(e.surface);
      if (!v1.isValid() || !v2.isValid()) continue;
      value = std::min(std::max(0.0, v1.toDouble()), std::max(0.0, v2.toDouble()));
    } else {
      const IPiece* piece = e.end == 1 ? c->getEnd1() : c->getEnd2();
      const QVariant v = piece->getProperty(e.surface);
      if (!v.isValid()) continue;
      bool ok = false;
      value = v.toDouble(&ok);
      if (!ok)
        throw Exception(QString("hertzmorph: surface property %1 of end %2 is '%3', not a number")
                            .arg(e.surface)
                            .arg(e.end)
                            .arg(v.toString()));
    }
    const unsigned index = native_index(i);
    const auto what = [&e] {
      return QString("property %1 inherited from surface property %2 of end %3")
          .arg(e.pfc, e.surface, e.end == 0 ? QString("1 and 2") : QString::number(e.end));
    };
    forward_with(what, [&] {
      if (std::get<double>(native_->getProperty(index)) == value) return;
      stiffnessCurrent_ = false;
      if (native_->setProperty(index, value)) timestep = true;
    });
  }
  return timestep;
}

bool ContactModelHertzMorph::endPropertyUpdated(const QString& name, const IContactMechanical* c) {
  bool known = false;
  for (const PropertyEntry& e : kProperties)
    if (e.surface != nullptr && name.compare(e.surface, Qt::CaseInsensitive) == 0) known = true;
  if (!known) return false;
  return updateInherited(c, name);
}

// The native state from PFC's: the gap, the increments (the same local axes: normal, e2, e3;
// normal > 0 opening), the ends' curvatures, the effective mass, and for each end with a shape
// the contact point in its body frame, projected onto its ellipsoid, and the shear axes there.
hertzmorph::plugin::ContactState ContactModelHertzMorph::nativeState(const ContactModelMechanicalState* state) const {
  hertzmorph::plugin::ContactState s;
  s.gap = state->gap_;
  s.relative_translation_increment = to_eigen(state->relativeTranslationalIncrement_);
  s.relative_rotation_increment = to_eigen(state->relativeAngularIncrement_);
  s.end1.principal_curvature[0] = state->end1Curvature_.x();
  s.end1.principal_curvature[1] = state->end1Curvature_.y();
  s.end2.principal_curvature[0] = state->end2Curvature_.x();
  s.end2.principal_curvature[1] = state->end2Curvature_.y();
  s.effective_mass = state->inertialMass_;
  s.energy_tracking = state->trackEnergy_;
  s.can_fail = state->canFail_;  // `model solve elastic`: no slip this step
  s.activated = state->activated();

  const IContactMechanical* c = state->getMechanicalContact();
  const IContact* contact = state->getContact();
  if (c == nullptr || contact == nullptr) return s;
  const DVect position = contact->getPosition();
  const CAxes axes = contact->getLocalSystem();
  for (int end = 1; end <= 2; ++end) {
    const uint de = end == 1 ? kwDe1 : kwDe2;
    const double diameter = std::get<double>(native_->getProperty(native_index(de)));
    if (!(diameter > 0.0)) continue;  // no shape: the native model uses PFC's curvatures
    const hertzmorph::ShapeParameters shape{
        std::get<double>(native_->getProperty(native_index(end == 1 ? kwOmega1 : kwOmega2))),
        std::get<double>(native_->getProperty(native_index(end == 1 ? kwSIndex1 : kwSIndex2))), diameter};
    const hertzmorph::SemiAxes semi = forward(end == 1 ? "shape of end 1" : "shape of end 2",
                                              [&] { return hertzmorph::semi_axes_eq5(shape); });
    const IPiece* piece = end == 1 ? c->getEnd1() : c->getEnd2();
    const IBody* body = piece->getIBody();
    DVect centre(0.0);
    Quat orientation = Quat::identity();  // an end without a body: its frame is the global one
    if (body != nullptr) {
      centre = body->getPosition();
      orientation = body->getOrient();
      const double norm = quat_norm(orientation);
      if (norm == 0.0)
        throw Exception("hertzmorph: end %1 has a shape (hm_de = %2 m) but its body's orientation is not tracked "
                        "(IBody::getOrient() is the zero quaternion): give the command "
                        "'model orientation-tracking on' before cycling",
                        end, diameter);
      if (!std::isfinite(norm))
        throw Exception("hertzmorph: end %1: its body's orientation quaternion (%2, %3, %4, %5) is not finite", end,
                        orientation.w(), orientation.i(), orientation.j(), orientation.k());
    } else {
      const IPieceMechanical* mechanical = end == 1 ? c->getEnd1Mechanical() : c->getEnd2Mechanical();
      if (mechanical == nullptr) throw Exception("hertzmorph: end " + QString::number(end) + " has neither a body nor a position");
      centre = mechanical->getPosition();
    }
    const DVect p = into_body_frame(orientation, position - centre);
    const double radial = std::sqrt(p.x() * p.x() / (semi.a * semi.a) + p.y() * p.y() / (semi.b * semi.b) +
                                    p.z() * p.z() / (semi.c * semi.c));
    if (!(radial > 0.0) || !std::isfinite(radial))
      throw Exception(QString("hertzmorph: the contact position is at the centre of end %1's body (or not finite): "
                              "no direction to project onto its ellipsoid")
                          .arg(end));
    hertzmorph::plugin::EndGeometry& g = end == 1 ? s.end1 : s.end2;
    g.surface_point_body = to_eigen(p / radial);
    g.has_surface_point = true;
    g.shear_s_body = to_eigen(into_body_frame(orientation, axes.e2()));
    g.shear_t_body = to_eigen(into_body_frame(orientation, axes.e3()));
    g.has_shear_axes = true;
  }
  return s;
}

// The effective stiffness for PFC's timestep: the native model's from its last step while that is
// current; else (a new contact, a property or the history changed since) the native model's at the
// current gap, from a scratch copy (same properties and history) stepped with a zero increment, so
// that validate does not change the contact's history.
void ContactModelHertzMorph::updateEffectiveStiffness(const hertzmorph::plugin::ContactState& state,
                                                      const double& timestep) {
  if (stiffnessCurrent_) return;
  if (!native_->checkActivity(state.gap) || state.gap >= native_->getActivityDistance()) {
    effectiveTranslationalStiffness_ = DVect2(0.0);
    return;
  }
  const auto& p = native_->properties();
  const bool damped = p.normal_damping_ratio > 0.0 || p.shear_damping_ratio > 0.0;
  if (damped && !(state.effective_mass > 0.0 && timestep > 0.0)) return;  // keep the last step's
  NativeModel* scratch = native_->clone();
  struct Destroyer {
    NativeModel* model;
    ~Destroyer() { model->destroy(); }
  } guard{scratch};
  hertzmorph::plugin::ContactState probe = state;
  probe.relative_translation_increment.setZero();
  probe.relative_rotation_increment.setZero();
  probe.energy_tracking = false;
  forward("validate (effective stiffness)", [&] {
    scratch->restore(native_->archive());
    scratch->forceDisplacementLaw(probe, timestep);
  });
  const hertzmorph::plugin::EffectiveStiffness k = scratch->getEffectiveTranslationalStiffness();
  effectiveTranslationalStiffness_ = DVect2(k.normal, k.shear);
  stiffnessCurrent_ = true;
}

bool ContactModelHertzMorph::validate(ContactModelMechanicalState* state, const double& timestep) {
  if (state == nullptr) throw Exception("hertzmorph: validate without a contact state");
  if (state->trackEnergy_) activateEnergy();
  updateInherited(state->getMechanicalContact(), QString());
  hertzmorph::plugin::ContactState s = nativeState(state);
  const bool active = forward("validate", [&] { return native_->validate(s, timestep); });
  updateEffectiveStiffness(s, timestep);
  return active;
}

bool ContactModelHertzMorph::forceDisplacementLaw(ContactModelMechanicalState* state, const double& timestep) {
  if (state == nullptr) throw Exception("hertzmorph: forceDisplacementLaw without a contact state");
  hertzmorph::plugin::ContactState s = nativeState(state);
  const bool wasSliding = native_->isSliding();
  const bool active = forward("forceDisplacementLaw", [&] { return native_->forceDisplacementLaw(s, timestep); });
  const hertzmorph::plugin::EffectiveStiffness k = native_->getEffectiveTranslationalStiffness();
  effectiveTranslationalStiffness_ = DVect2(k.normal, k.shear);
  stiffnessCurrent_ = true;
  if (state->activated()) fireEvent(fActivated, state, false);
  const bool sliding = native_->isSliding();
  if (sliding != wasSliding) fireEvent(fSlipChange, state, sliding);
  return active;
}

// A FISH callback event, as Itasca's models fire it: nothing unless the host gave the event a
// slot (setEventVal: slot >= 0); else the contact (and for slip_change 0 when slip starts, 1
// when it ends) handed to the program's FISH callback list with the slot.
void ContactModelHertzMorph::fireEvent(FishCallEvents event, const ContactModelMechanicalState* state,
                                       bool slipStarted) const {
  const auto slotIndex = static_cast<decltype(cmEvents_.size())>(event);
  if (slotIndex >= cmEvents_.size() || cmEvents_[slotIndex] < 0) return;
  const char* name = event == fActivated ? "contact_activated" : "slip_change";
  const IContact* contact = state->getContact();
  const IProgram* program = state->getProgram();
  if (contact == nullptr || program == nullptr)
    throw Exception("hertzmorph: FISH event %1 has a callback but the state gives no %2", name,
                    contact == nullptr ? "contact" : "program");
  auto* list = const_cast<IFishCallList*>(program->findInterface<IFishCallList>());
  if (list == nullptr) throw Exception("hertzmorph: FISH event %1 has a callback but the program has no FISH callback list", name);
  std::vector<fish::Parameter> arguments = {fish::Parameter(contact->getIThing())};
  if (event == fSlipChange) arguments.push_back(fish::Parameter(static_cast<qint64>(slipStarted ? 0 : 1)));
  list->setCMFishCallArguments(contact, arguments, cmEvents_[slotIndex]);
}

double ContactModelHertzMorph::getActivityDistance() const { return native_->getActivityDistance(); }

bool ContactModelHertzMorph::checkActivity(const double& gap) { return native_->checkActivity(gap); }

bool ContactModelHertzMorph::isSliding() const { return native_->isSliding(); }

void ContactModelHertzMorph::resetForcesAndMoments() {
  native_->resetForcesAndMoments();
  effectiveTranslationalStiffness_ = DVect2(0.0);
  stiffnessCurrent_ = false;
}

void ContactModelHertzMorph::setForce(const DVect& v, IContact* c) {
  const double gap = c != nullptr ? c->getGap() : 0.0;
  forward("setForce", [&] { native_->setForce(to_eigen(v), gap); });
  stiffnessCurrent_ = false;
}

void ContactModelHertzMorph::setArea(const double& d) {
  if (!(d >= 0.0) || !std::isfinite(d))
    throw Exception(QString("hertzmorph: area = %1 is out of range; valid range is [0, inf) m^2").arg(d));
  userArea_ = d;
}

// PFC's add-and-zero hand-over (ball moving between wall facets): the native model turns the
// old model's shear force into the new axes, adds it to ours and zeroes the old one's; the
// energies move across.
void ContactModelHertzMorph::propagateStateInformation(IContactModelMechanical* oldCm, const CAxes& oldSystem,
                                                       const CAxes& newSystem) {
  if (oldCm == nullptr) return;
  if (oldCm->getContactModel()->getName().compare(getName(), Qt::CaseInsensitive) != 0) return;
  auto* old = dynamic_cast<ContactModelHertzMorph*>(oldCm->getContactModel());
  if (old == nullptr || old == this) return;
  forward("propagateStateInformation", [&] {
    native_->propagateStateInformation(*old->native_, to_native_axes(oldSystem), to_native_axes(newSystem));
  });
  if (old->energyActivated_) energyActivated_ = true;
  stiffnessCurrent_ = false;
}

// Properties, not forces (a contact with a new wall facet takes the old one's properties).
void ContactModelHertzMorph::setNonForcePropsFrom(IContactModel* oldCM) {
  if (oldCM == nullptr || oldCM->getName().compare(getName(), Qt::CaseInsensitive) != 0) return;
  auto* old = dynamic_cast<ContactModelHertzMorph*>(oldCM);
  if (old == nullptr || old == this) return;
  forward("setNonForcePropsFrom", [&] { native_->copy(*old->native_); });
  stiffnessCurrent_ = false;
  inheritanceField_ = old->inheritanceField_;
  userArea_ = old->userArea_;
}

double ContactModelHertzMorph::getEnergy(uint i) const {
  const unsigned index = native_energy_index(i);
  return forward("getEnergy", [&] { return native_->getEnergy(index); });
}

bool ContactModelHertzMorph::getEnergyAccumulate(uint i) const {
  const unsigned index = native_energy_index(i);
  return forward("getEnergyAccumulate", [&] { return native_->getEnergyAccumulate(index); });
}

void ContactModelHertzMorph::setEnergy(uint i, const double& d) {
  const unsigned index = native_energy_index(i);
  if (!energyActivated_) return;  // no storage until tracking is on (as Itasca's models)
  forward("setEnergy", [&] { native_->setEnergy(index, d); });
}

// Energy storage exists only once PFC switches tracking on: the native model allocates it on
// its first setEnergy (values kept).
void ContactModelHertzMorph::activateEnergy() {
  if (energyActivated_) return;
  energyActivated_ = true;
  for (uint i = 1; i <= kNativeEnergies.size(); ++i) {
    const unsigned index = native_energy_index(i);
    forward("activateEnergy", [&] { native_->setEnergy(index, native_->getEnergy(index)); });
  }
}

DVect ContactModelHertzMorph::getForce(const IContactMechanical*) const { return to_dvect(native_->getForce()); }

// PFC 6+: the total moment on each end, the lever arm of the force included (through the
// contact's helpers), plus the model's own moment (none for this model, from the native one).
DAVect ContactModelHertzMorph::getMomentOn1(const IContactMechanical* c) const {
  const DVect force = getForce(c);
  DAVect ret = to_dvect(native_->getMomentOn1());
  if (c != nullptr) c->updateResultingTorqueOn1Local(force, &ret);
  return ret;
}

DAVect ContactModelHertzMorph::getMomentOn2(const IContactMechanical* c) const {
  const DVect force = getForce(c);
  DAVect ret = to_dvect(native_->getMomentOn2());
  if (c != nullptr) c->updateResultingTorqueOn2Local(force, &ret);
  return ret;
}

}  // namespace cmodelsxd
