// A fake PFC host for the PFC adapter's contract test: the stand-in interfaces of
// contactmodel/pfc/sdk_standin implemented the way PFC behaves, with plain data the test sets
// (bodies' centroids and orientations, pieces with surface properties, a contact with its
// position, local system, gap and curvatures), the loading of the plugin by its four C entry
// points, and the state object PFC hands a model each step. Not Itasca's code.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "contactmodel/src/contactmodelmechanical.h"
#include "fish/src/parameter.h"
#include "kernel/interface/iprogram.h"
#include "module/interface/ibody.h"
#include "module/interface/icontact.h"
#include "module/interface/icontactmechanical.h"
#include "module/interface/ifishcalllist.h"
#include "module/interface/ipiece.h"
#include "module/interface/ipiecemechanical.h"

namespace fakepfc {

using namespace itascaxd;
using cmodels3d::ContactModel;
using cmodels3d::ContactModelMechanical;
using cmodels3d::ContactModelMechanicalState;

// A rigid body: a ball or a clump (centroid and orientation, body frame -> global).
class Body : public IBody {
 public:
  IPiece* getFirstPiece() override { return first_; }
  const IPiece* getFirstPiece() const override { return first_; }
  Quat getOrient() const override { return orientation; }
  DVect getPosition() const override { return position; }

  DVect position{0.0};
  // PFC with `model orientation-tracking on`; Quat() (zero) is what an untracked body gives.
  Quat orientation = Quat::identity();
  IPiece* first_ = nullptr;
};

// A piece (a ball, or a clump's pebble) with its surface properties, names case-insensitive
// as in PFC.
class Piece : public IPiece, public IPieceMechanical {
 public:
  explicit Piece(Body* body) : body_(body) { body->first_ = this; }
  IBody* getIBody() override { return detached ? nullptr : body_; }
  const IBody* getIBody() const override { return detached ? nullptr : body_; }
  bool setProperty(const QString& name, const QVariant& v) override;
  QVariant getProperty(const QString& name) const override;
  QStringList getAllProperties() const override;
  bool isProperty(const QString& name) const override;

  const IPiece* getIPiece() const override { return this; }
  IPiece* getIPiece() override { return this; }
  DVect getVelocity() const override { return DVect(0.0); }
  DAVect getAngVelocity() const override { return DAVect(0.0); }
  DVect getPosition() const override { return body_->position; }

  // A piece without a body (getIBody() null), e.g. a wall facet; its position stays the body's.
  bool detached = false;

 private:
  Body* body_;
  std::map<std::string, QVariant> properties_;
};

// A PFC object as FISH sees it (what a callback's pointer argument refers to).
class Thing : public itasca::IThing {
 public:
  explicit Thing(quint64 id) : id_(id) {}
  quint64 getID() const override { return id_; }
  QString getTypeName() const override { return "contact"; }

 private:
  quint64 id_;
};

// The program's FISH callback list: records every event a model queues.
class FishCallList : public IFishCallList {
 public:
  struct Call {
    const IContact* contact;
    std::vector<fish::Parameter> arguments;
    int slot;
  };
  void setCMFishCallArguments(const IContact* c, const std::vector<fish::Parameter>& arg, int slot) override {
    calls.push_back({c, arg, slot});
  }
  std::vector<Call> calls;
};

// The running program: finds its FISH callback list by type name, as PFC's IProgram does.
class Program : public itasca::IProgram {
 public:
  void* findInterface(const QString& name) override;
  const void* findInterface(const QString& name) const override;
  FishCallList fishCalls;
};

// The program every State hands out (one per process, as PFC's).
Program& program();

// A mechanical contact between two pieces; owns its contact model (freed by destroy()).
class Contact : public IContact, public IContactMechanical {
 public:
  Contact(Piece* end1, Piece* end2) : thing_(next_id_++), end1_(end1), end2_(end2) {}
  ~Contact() override;
  Contact(const Contact&) = delete;
  Contact& operator=(const Contact&) = delete;

  // PFC's setModel: a clone of the prototype, then copy() of its properties.
  ContactModelMechanical* setModelFrom(const ContactModelMechanical& prototype);
  ContactModelMechanical* model() const { return model_; }

  // IContact
  itasca::IThing* getIThing() override { return &thing_; }
  const itasca::IThing* getIThing() const override { return &thing_; }
  QString getTypeName() const override { return "ball-ball"; }
  IPiece* getEnd1() override { return end1_; }
  const IPiece* getEnd1() const override { return end1_; }
  IPiece* getEnd2() override { return end2_; }
  const IPiece* getEnd2() const override { return end2_; }
  CAxes getLocalSystem() const override { return axes; }
  DVect getPosition() const override { return position; }
  DVect3 getNormal() const override { return axes.e1(); }
  double getGap() const override { return gap; }
  IContactModel* getModel() override { return model_; }
  const IContactModel* getModel() const override { return model_; }

  // IContactMechanical
  const IContact* getContact() const override { return this; }
  IContact* getContact() override { return this; }
  const IPieceMechanical* getEnd1Mechanical() const override { return end1_; }
  IPieceMechanical* getEnd1Mechanical() override { return end1_; }
  const IPieceMechanical* getEnd2Mechanical() const override { return end2_; }
  IPieceMechanical* getEnd2Mechanical() override { return end2_; }
  DVect2 getEnd1Curvature() const override { return curvature1; }
  DVect2 getEnd2Curvature() const override { return curvature2; }
  const IContactModelMechanical* getModelMechanical() const override { return model_; }
  IContactModelMechanical* getModelMechanical() override { return model_; }
  DVect getLocalForce() const override { return model_ ? model_->getForce(this) : DVect(0.0); }
  // The force on end 2 (local) acts at the contact position; end 1 gets its negative. The
  // torque about each end's body centroid, in the local system, is added to *ret.
  void updateResultingTorqueOn1Local(const DVect& forceOn2, DAVect* ret) const override;
  void updateResultingTorqueOn2Local(const DVect& forceOn2, DAVect* ret) const override;
  DVect inGlobal(const DVect& v) const override { return axes.toGlobal(v); }
  DVect inLocal(const DVect& v) const override { return axes.toLocal(v); }

  CAxes axes;  // uninitialised (NaN in the stand-in) until the test sets it
  DVect position{0.0};
  double gap = 0.0;
  DVect2 curvature1{0.0}, curvature2{0.0};

 private:
  static quint64 next_id_;
  Thing thing_;
  Piece* end1_;
  Piece* end2_;
  ContactModelMechanical* model_ = nullptr;
};

// What PFC hands the model in validate() and forceDisplacementLaw().
class State : public ContactModelMechanicalState {
 public:
  explicit State(const Contact* contact) : contact_(contact) {}
  const itasca::IProgram* getProgram() const override { return &program(); }
  const IContactMechanical* getMechanicalContact() const override { return contact_; }
  const IContact* getContact() const override { return contact_; }
  // Fills gap and curvatures from the contact, as PFC does before each call.
  void refresh() {
    gap_ = contact_->gap;
    end1Curvature_ = contact_->curvature1;
    end2Curvature_ = contact_->curvature2;
  }

 private:
  const Contact* contact_;
};

// A contact-model DLL loaded the way PFC loads one: dlopen, the four C entry points.
class PluginLibrary {
 public:
  explicit PluginLibrary(const std::string& path);
  ~PluginLibrary();
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  std::string name() const { return name_(); }
  unsigned majorVersion() const { return major_(); }
  unsigned minorVersion() const { return minor_(); }
  // createInstance() as a mechanical model (PFC's cast of the returned pointer).
  ContactModelMechanical* createInstance() const;

 private:
  void* handle_ = nullptr;
  const char* (*name_)() = nullptr;
  unsigned (*major_)() = nullptr;
  unsigned (*minor_)() = nullptr;
  void* (*create_)() = nullptr;
};

// A model's save-file record, as PFC writes one: archive() into an ArchiveStream, then the
// stream's bytes (bufferSize, writeToStream) into the file's QDataStream, length first.
QByteArray save_record(ContactModel& model);
// The reverse: the record's bytes into a fresh Restore stream (readFromStream), then archive().
void restore_record(ContactModel& model, const QByteArray& record);

// Frees a model through its own destroy().
struct Destroy {
  void operator()(ContactModelMechanical* m) const {
    if (m) m->destroy();
  }
};
using ModelPtr = std::unique_ptr<ContactModelMechanical, Destroy>;

}  // namespace fakepfc
