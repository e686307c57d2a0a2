#include "fake_pfc_host.h"

#include <dlfcn.h>

#include <QtCore/QBuffer>
#include <QtCore/QDataStream>

#include <stdexcept>
#include <typeinfo>

namespace fakepfc {

quint64 Contact::next_id_ = 1;

void* Program::findInterface(const QString& name) {
  if (name == typeid(IFishCallList).name()) return &fishCalls;
  return nullptr;
}
const void* Program::findInterface(const QString& name) const { return const_cast<Program*>(this)->findInterface(name); }

Program& program() {
  static Program p;
  return p;
}

bool Piece::setProperty(const QString& name, const QVariant& v) {
  properties_[name.toLower().toStdString()] = v;
  return true;
}

QVariant Piece::getProperty(const QString& name) const {
  const auto it = properties_.find(name.toLower().toStdString());
  return it == properties_.end() ? QVariant() : it->second;
}

QStringList Piece::getAllProperties() const {
  QStringList names;
  for (const auto& [name, value] : properties_) names << QString::fromStdString(name);
  return names;
}

bool Piece::isProperty(const QString& name) const { return properties_.count(name.toLower().toStdString()) != 0; }

Contact::~Contact() {
  if (model_) model_->destroy();
}

ContactModelMechanical* Contact::setModelFrom(const ContactModelMechanical& prototype) {
  ContactModelMechanical* model = prototype.clone();
  model->copy(&prototype);
  if (model_) model_->destroy();
  model_ = model;
  return model_;
}

void Contact::updateResultingTorqueOn1Local(const DVect& forceOn2, DAVect* ret) const {
  const DVect arm = position - end1_->getIBody()->getPosition();
  *ret += axes.toLocal(arm & (-axes.toGlobal(forceOn2)));
}

void Contact::updateResultingTorqueOn2Local(const DVect& forceOn2, DAVect* ret) const {
  const DVect arm = position - end2_->getIBody()->getPosition();
  *ret += axes.toLocal(arm & axes.toGlobal(forceOn2));
}

QByteArray save_record(ContactModel& model) {
  ArchiveStream stream(256, ArchiveStream::Save);
  model.archive(stream);
  const size_t n = stream.bufferSize();
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  QDataStream out(&buffer);
  if (stream.writeToStream(out, static_cast<std::streamsize>(n)) != static_cast<std::streamsize>(n))
    throw std::runtime_error("save_record: short write");
  return bytes;
}

void restore_record(ContactModel& model, const QByteArray& record) {
  QByteArray bytes = record;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::ReadOnly);
  QDataStream in(&buffer);
  ArchiveStream stream(static_cast<size_t>(bytes.size()), ArchiveStream::Restore);
  stream.readFromStream(in, bytes.size());
  model.archive(stream);
}

namespace {
template <class F>
F symbol(void* handle, const char* name, const std::string& path) {
  void* s = dlsym(handle, name);
  if (s == nullptr) throw std::runtime_error(path + ": no symbol " + name);
  return reinterpret_cast<F>(s);
}
}  // namespace

PluginLibrary::PluginLibrary(const std::string& path) {
  handle_ = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle_ == nullptr) throw std::runtime_error(path + ": " + dlerror());
  name_ = symbol<const char* (*)()>(handle_, "getName", path);
  major_ = symbol<unsigned (*)()>(handle_, "getMajorVersion", path);
  minor_ = symbol<unsigned (*)()>(handle_, "getMinorVersion", path);
  create_ = symbol<void* (*)()>(handle_, "createInstance", path);
}

PluginLibrary::~PluginLibrary() {
  if (handle_) dlclose(handle_);
}

ContactModelMechanical* PluginLibrary::createInstance() const {
  auto* model = static_cast<ContactModel*>(create_());
  auto* mechanical = dynamic_cast<ContactModelMechanical*>(model);
  if (mechanical == nullptr) throw std::runtime_error("createInstance: not a mechanical contact model");
  return mechanical;
}

}  // namespace fakepfc
