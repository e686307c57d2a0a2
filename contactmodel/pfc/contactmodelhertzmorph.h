#pragma once
// contactmodelhertzmorph.h
//
// The hertzmorph contact model as an Itasca PFC3D contact-model plugin (PFC 7 interface; see
// docs/pfc.md). A source adapter: it owns an instance of the project's native model
// (hertzmorph::plugin::HertzMorphModel, contactmodel/hertzmorph_model.cpp, compiled into the
// same DLL) and forwards every call to it, translating Itasca's types and conventions (QVariant
// properties with PFC names, DVect/CAxes, ContactModelMechanicalState, surface-property
// inheritance, ArchiveStream, ::Exception, FISH callback events). The force law itself is only in the native
// model, so PFC and the project's own host compute with the same pure functions.
//
// Shape inside PFC: PFC has no ellipsoids; the article's bodies are bubble-packed clumps. Each
// end's shape (hm_omega, hm_sindex, hm_de) is inherited from its pebbles' (or ball's) surface
// properties; each step the adapter takes the contact position into the end's body frame
// (clump centroid and orientation) and projects it along the body-frame ray onto that end's
// ellipsoid before the native model evaluates the curvature there, because pebble contact
// points are not exactly on the ellipsoid.

// 3D only. Checked before any SDK header, so that a 2D build (DIM=2) stops here with this
// message instead of a cascade of errors in 3D code; the missing include makes GCC and clang
// stop at once (MSVC stops at #error).
#if !defined(DIM) || DIM != 3
#error "hertzmorph: the PFC adapter is for PFC3D only: compile it with DIM=3 (the preprocessor definition of Itasca's 3D plug-in project)"
#include "hertzmorph-pfc-adapter-requires-DIM-3"
#endif

#include "contactmodel/src/contactmodelmechanical.h"

#ifdef HERTZMORPH_LIB
#define HERTZMORPH_EXPORT EXPORT_TAG
#elif defined(NO_MODEL_IMPORT)
#define HERTZMORPH_EXPORT
#else
#define HERTZMORPH_EXPORT IMPORT_TAG
#endif

namespace hertzmorph::plugin {
class HertzMorphModel;
struct ContactState;
}  // namespace hertzmorph::plugin

namespace cmodelsxd {
using namespace itasca;

class ContactModelHertzMorph : public ContactModelMechanical {
 public:
  // PFC property keys: the 1-based positions in getProperties().
  enum PropertyKeys {
    kwConvention = 1,
    kwEmod1,
    kwPoiss1,
    kwEmod2,
    kwPoiss2,
    kwFric,
    kwDpNRatio,
    kwDpSRatio,
    kwDpMode,
    kwRGap,
    kwOmega1,
    kwSIndex1,
    kwDe1,
    kwOmega2,
    kwSIndex2,
    kwDe2,
    kwShearComb,
    kwForce,  // first read-only
    kwFn,
    kwFh,
    kwFdn,
    kwFs,
    kwFsd,
    kwRm,
    kwKn,
    kwKs,
    kwOverlap,
    kwSlip,
    kwGForce,
    kwPropertyCount = kwGForce
  };
  enum EnergyKeys { kwEStrain = 1, kwESlip, kwEDashpot };
  // FISH callback events, in getFishCallEvents()'s order (the slots of cmEvents_).
  enum FishCallEvents { fActivated = 0, fSlipChange };
  // The archive's format (archive()): a tag, this version, the payload's length, the payload,
  // its checksum.
  static constexpr quint32 kArchiveTag = 0x464d4d48u;  // "HMMF" in little-endian bytes
  static constexpr quint32 kArchiveFormat = 1;

  HERTZMORPH_EXPORT ContactModelHertzMorph();
  HERTZMORPH_EXPORT ~ContactModelHertzMorph() override;
  ContactModelHertzMorph(const ContactModelHertzMorph&) = delete;
  ContactModelHertzMorph& operator=(const ContactModelHertzMorph&) = delete;

  void copy(const ContactModel* c) override;
  void archive(ArchiveStream&) override;

  QString getName() const override { return "hertzmorph"; }
  void setIndex(int i) override { index_ = i; }
  int getIndex() const override { return index_; }

  QString getProperties() const override;
  QVariant getProperty(uint i, const IContact* con = nullptr) const override;
  bool getPropertyGlobal(uint i) const override;
  bool setProperty(uint i, const QVariant& v, IContact* con = nullptr) override;
  bool getPropertyReadOnly(uint i) const override;
  bool supportsInheritance(uint i) const override;
  bool getInheritance(uint i) const override;
  void setInheritance(uint i, bool b) override;

  // As Itasca's example model: contact_activated (argument: the contact) and slip_change
  // (arguments: the contact, 0 when slip starts, 1 when it ends).
  QString getFishCallEvents() const override { return "contact_activated,slip_change"; }

  QString getEnergies() const override { return "energy-strain,energy-slip,energy-dashpot"; }
  double getEnergy(uint i) const override;
  bool getEnergyAccumulate(uint i) const override;
  void setEnergy(uint i, const double& d) override;
  void activateEnergy() override;
  bool getEnergyActivated() const override { return energyActivated_; }

  uint getMinorVersion() const override;

  ContactModelHertzMorph* clone() const override { return NEWC(ContactModelHertzMorph()); }
  double getActivityDistance() const override;
  bool isOKToDelete() const override { return true; }
  void resetForcesAndMoments() override;
  void setForce(const DVect& v, IContact* c) override;
  void setArea(const double& d) override;
  double getArea() const override { return userArea_; }

  bool checkActivity(const double& gap) override;
  bool isSliding() const override;
  bool isBonded() const override { return false; }
  void propagateStateInformation(IContactModelMechanical* oldCm, const CAxes& oldSystem = CAxes(),
                                 const CAxes& newSystem = CAxes()) override;
  void setNonForcePropsFrom(IContactModel* oldCM) override;

  bool endPropertyUpdated(const QString& name, const IContactMechanical* c) override;
  bool validate(ContactModelMechanicalState* state, const double& timestep) override;
  bool forceDisplacementLaw(ContactModelMechanicalState* state, const double& timestep) override;
  DVect2 getEffectiveTranslationalStiffness() const override { return effectiveTranslationalStiffness_; }
  DAVect getEffectiveRotationalStiffness() const override { return DAVect(0.0); }

  DVect getForce(const IContactMechanical*) const override;
  DAVect getMomentOn1(const IContactMechanical*) const override;
  DAVect getMomentOn2(const IContactMechanical*) const override;

  // The owned native model (read-only), e.g. for a host that wants the native results.
  const hertzmorph::plugin::HertzMorphModel& nativeModel() const { return *native_; }

 private:
  static int index_;
  bool updateInherited(const IContactMechanical* c, const QString& onlySurfaceName);
  hertzmorph::plugin::ContactState nativeState(const ContactModelMechanicalState* state) const;
  void fireEvent(FishCallEvents event, const ContactModelMechanicalState* state, bool slipStarted) const;
  void updateEffectiveStiffness(const hertzmorph::plugin::ContactState& state, const double& timestep);

  hertzmorph::plugin::HertzMorphModel* native_;  // created with new, freed with destroy()
  quint32 inheritanceField_;                     // bit i: property i inherits from the ends
  bool energyActivated_ = false;
  double userArea_ = 0.0;  // setArea's value; the Hertzian law does not use an area
  DVect2 effectiveTranslationalStiffness_ = DVect2(0.0);
  bool stiffnessCurrent_ = false;  // effectiveTranslationalStiffness_ is the native model's current one
};
}  // namespace cmodelsxd
