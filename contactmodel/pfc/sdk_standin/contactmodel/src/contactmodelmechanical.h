// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "contactmodel/src/contactmodelmechanical.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "contactmodel.h"
#include "contactmodel/interface/icontactmodelmechanical.h"

namespace itascaxd {
class IContactMechanical;
class IContactThermal;
}  // namespace itascaxd

namespace cmodelsxd {
using namespace itasca;
using namespace itascaxd;

class ContactModelThermalState;

// What the code hands a mechanical model in validate() and forceDisplacementLaw(). The
// increments are of end 2 relative to end 1 over the step, in the contact's local system
// (normal component > 0 when the contact opens).
class ContactModelMechanicalState : public ContactModelState {
 public:
  ContactModelMechanicalState()
      : relativeTranslationalIncrement_(0.0),
        relativeAngularIncrement_(0.0),
        end1Curvature_(0.0),
        end2Curvature_(0.0),
        inertialMass_(0.0),
        gap_(0.0),
        canFail_(true) {}
  virtual ~ContactModelMechanicalState() {}
  virtual const IContactMechanical* getMechanicalContact() const = 0;
  virtual const IContact* getContact() const = 0;

  DVect relativeTranslationalIncrement_;
  DAVect relativeAngularIncrement_;
  DVect2 end1Curvature_;  // principal curvatures of end 1 (min, max)
  DVect2 end2Curvature_;
  double inertialMass_;  // the contact's effective inertial mass (for viscous damping)
  double gap_;           // < 0: overlap
  bool canFail_;         // false under `model solve elastic`: no slip or failure
};

class CONTACTMODEL_EXPORT ContactModelMechanical : public ContactModel, public IContactModelMechanical {
 public:
  ContactModelMechanical();
  virtual ~ContactModelMechanical();

  static const char* getPluginPrefix() { return "contactmodelmechanical"; }
  static const char* getPluginDirectory() { return "contactmodels/mechanical"; }

  virtual bool isOKToDelete() const { return true; }
  virtual ContactModel* getContactModel() { return this; }
  virtual const ContactModel* getContactModel() const { return this; }
  virtual bool checkActivity(const double&) { return false; }
  virtual bool isSliding() const { return false; }
  virtual bool isBonded() const { return false; }
  virtual void unbond() {}
  virtual bool hasNormal() const { return false; }
  virtual DVect3 getNormal() const { return DVect3(0.0); }
  virtual void propagateStateInformation(IContactModelMechanical*, const CAxes& = CAxes(), const CAxes& = CAxes()) {}
  // Called when a surface property of an end whose name matches an inheritable property
  // changes; returns true when the timestep must be recomputed.
  virtual bool endPropertyUpdated(const QString& name, const IContactMechanical* c) = 0;
  virtual bool validate(ContactModelMechanicalState* state, const double& timestep) = 0;
  virtual bool forceDisplacementLaw(ContactModelMechanicalState* state, const double& timestep) = 0;
  virtual bool thermalCoupling(ContactModelMechanicalState*, ContactModelThermalState*, IContactThermal*,
                               const double&) {
    return false;
  }
  virtual DVect2 getTimestepLimits(ContactModelMechanicalState*, const double&) const {
    return DVect2(0.0, limits<double>::max());
  }
  virtual DVect2 getEffectiveTranslationalStiffness() const { return DVect2(0.0, 0.0); }
  virtual DAVect getEffectiveRotationalStiffness() const { return DAVect(0.0); }
  virtual void getSphereList(const IContact*, std::vector<DVect>*, std::vector<double>*, std::vector<double>*) {}
#ifdef THREED
  virtual void getDiskList(const IContact*, std::vector<DVect>*, std::vector<DVect>*, std::vector<double>*,
                           std::vector<double>*) {}
#endif
  virtual void getCylinderList(const IContact*, std::vector<DVect>*, std::vector<DVect>*, std::vector<double>*,
                               std::vector<double>*, std::vector<double>*) {}
  // The force on end 2 (local system) and the total moments on each end (local system; in
  // PFC 6+ the lever arm of the force included).
  virtual DVect getForce(const IContactMechanical*) const { return DVect(0.0); }
  virtual DAVect getMomentOn1(const IContactMechanical*) const { return DAVect(0.0); }
  virtual DAVect getMomentOn2(const IContactMechanical* c) const { return getMomentOn1(c); }
  virtual ContactModelMechanical* clone() const { throw Exception("Must be reimplemented."); }
};
}  // namespace cmodelsxd
