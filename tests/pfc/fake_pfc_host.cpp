#include "fake_pfc_host.h"

#include <dlfcn.h>

#include <stdexcept>

namespace fakepfc {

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
