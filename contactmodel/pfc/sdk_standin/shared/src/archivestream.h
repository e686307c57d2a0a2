// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "shared/src/archivestream.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include <cstddef>
#include <vector>

#include "base/src/baseexception.h"
#include "base/src/vect.h"

// Save/restore stream: `stream & value` writes value when saving and reads it back into value
// when restoring, so one archive() function serves both directions. The stand-in keeps the
// values in memory in order; PFC's writes them to its save file.
class ArchiveStream {
 public:
  enum ArchiveState { Save, Restore };

  ArchiveState getArchiveState() const { return state_; }
  // Stand-in only (the host's side): switch a saved stream to reading it back from the start.
  void setArchiveState(ArchiveState state) {
    state_ = state;
    cursor_ = 0;
  }

  ArchiveStream& operator&(bool& v) { return item(v); }
  ArchiveStream& operator&(int& v) { return item(v); }
  ArchiveStream& operator&(quint32& v) { return item(v); }
  ArchiveStream& operator&(double& v) { return item(v); }
  ArchiveStream& operator&(QString& v) { return item(v); }
  ArchiveStream& operator&(DVect2& v) { return item(v); }
  ArchiveStream& operator&(DVect3& v) { return item(v); }

 private:
  template <class T>
  ArchiveStream& item(T& v) {
    if (state_ == Save) {
      values_.push_back(QVariant::fromValue(v));
    } else {
      if (cursor_ >= values_.size()) throw itasca::Exception("ArchiveStream: read past the end of the archive");
      const QVariant& stored = values_[cursor_++];
      if (!stored.canConvert<T>() || stored.userType() != qMetaTypeId<T>())
        throw itasca::Exception("ArchiveStream: the archive holds another type at this position");
      v = stored.value<T>();
    }
    return *this;
  }

  ArchiveState state_ = Save;
  std::vector<QVariant> values_;
  std::size_t cursor_ = 0;
};
