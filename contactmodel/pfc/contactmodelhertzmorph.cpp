// contactmodelhertzmorph.cpp: the PFC adapter of the hertzmorph contact model (see the header
// and docs/pfc.md). Every number comes from the owned native model; this file only translates.
#include "contactmodelhertzmorph.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <string>

#include "hertzmorph/contact_model_mechanical.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph_model.h"
#include "module/interface/ibody.h"
#include "module/interface/icontact.h"
#include "module/interface/icontactmechanical.h"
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

// Runs a native call; the native model's errors become itasca::Exception with its message.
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

// Body-frame components of a global vector: the inverse rotation of the body's orientation.
// (Itasca's Quat is read through its four components only: the one place of this file that
// depends on that class's member names.)
DVect into_body_frame(const Quat& q, const DVect& v) {
  const double norm = std::sqrt(q.w() * q.w() + q.i() * q.i() + q.j() * q.j() + q.k() * q.k());
  if (!(norm > 0.0) || !std::isfinite(norm)) throw Exception("hertzmorph: a body's orientation quaternion is not finite and non-zero");
  const double w = q.w() / norm;
  const DVect u = DVect(-q.i(), -q.j(), -q.k()) / norm;  // the conjugate: global -> body
  const DVect t = (u & v) * 2.0;
  return v + t * w + (u & t);
}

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

void ContactModelHertzMorph::archive(ArchiveStream& stream) {
  QString state;
  if (stream.getArchiveState() == ArchiveStream::Save) state = QString::fromStdString(native_->archive());
  stream & state;
  stream & inheritanceField_;
  stream & energyActivated_;
  stream & userArea_;
  stream & effectiveTranslationalStiffness_;
  if (stream.getArchiveState() == ArchiveStream::Restore) {
    forward("restore", [&] { native_->restore(state.toStdString()); });
    stiffnessCurrent_ = false;
  }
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
    Quat orientation;
    if (body != nullptr) {
      centre = body->getPosition();
      orientation = body->getOrient();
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
  const bool active = forward("forceDisplacementLaw", [&] { return native_->forceDisplacementLaw(s, timestep); });
  const hertzmorph::plugin::EffectiveStiffness k = native_->getEffectiveTranslationalStiffness();
  effectiveTranslationalStiffness_ = DVect2(k.normal, k.shear);
  stiffnessCurrent_ = true;
  return active;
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
