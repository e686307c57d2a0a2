// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "shared/src/archivestream.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include "exportshared.h"
#include <iostream>
#include <stdexcept>
#include <streambuf>
#include <vector>

#include "base/src/basestring.h"
#include "base/src/baseqexception.h"
// As in the SDK's header:
using namespace std;

class QDataStream;

// The memory behind an ArchiveStream (out of line in libpfc_sdk_standin).
class SHARED_EXPORT ArchiveBufferResources {
 public:
  ArchiveBufferResources(size_t s);
  virtual ~ArchiveBufferResources();
  virtual void reset(size_t s);

 protected:
  char* reallocbuf(size_t s);
  char* bfptr_;
  size_t size_;
  size_t inisize_;
};

// A growing in-memory stream buffer: written while saving, then copied to the save file
// (writeToStream); read back from the file (readFromStream) and then read while restoring.
class ArchiveBuffer : private ArchiveBufferResources, public streambuf {
 public:
  SHARED_EXPORT ArchiveBuffer(size_t s);
  SHARED_EXPORT size_t inisize() { return inisize_; }
  SHARED_EXPORT size_t size() { return size_; }
  SHARED_EXPORT size_t shrinkToFit();
  SHARED_EXPORT void reset(size_t s);
  SHARED_EXPORT streamsize writeToStream(QDataStream& ds, streamsize n);
  SHARED_EXPORT streamsize readFromStream(QDataStream& ds, streamsize n);

 protected:
  virtual ArchiveBuffer* setbuf(char* s, streamsize n) override;
  char* reallocbuf();
  void setpp(char_type* first, char_type* next, char_type* last);

 private:
  int_type underflow() override;
  int_type overflow(int_type ch) override;
};

// PFC's save/restore stream: a std::iostream over an ArchiveBuffer.
class ArchiveStream : public ArchiveBuffer, public iostream {
 public:
  enum ArchiveState { Save = 0, Restore };
  SHARED_EXPORT ArchiveStream(size_t s, ArchiveState state = ArchiveStream::Save);
  SHARED_EXPORT void reset(size_t s, ArchiveState state);
  SHARED_EXPORT size_t bufferSize() { return shrinkToFit(); }
  SHARED_EXPORT ArchiveState getArchiveState() const { return state_; }
  SHARED_EXPORT void setRestoreVersion(UInt i) { restoreVersion_ = i; }
  SHARED_EXPORT UInt getRestoreVersion() const { return restoreVersion_; }
  SHARED_EXPORT void setCount(UInt i) { count_ = i; }
  SHARED_EXPORT UInt getCount() const { return count_; }

 private:
  ArchiveState state_;
  UInt restoreVersion_;
  UInt count_;
};

// The SDK's generic operator: sizeof(T) RAW BYTES of t, whatever T is (for a class with a
// pointer inside, e.g. QString, that stores the pointer). Restoring past the end throws
// std::runtime_error.
template <class T>
inline ArchiveStream& operator&(ArchiveStream& a, T& t) {
  if (a.getArchiveState() == ArchiveStream::Save) {
    a.write(reinterpret_cast<const char*>(&t), sizeof(t));
  } else {
    a.read(reinterpret_cast<char*>(&t), sizeof(t));
    if (a.fail()) throw std::runtime_error("Memory overflow in ArchiveStream.");
  }
  a.setCount(a.getCount() + 1);
  return a;
}

// Strings cannot be archived with the operator: it throws.
inline ArchiveStream& operator&(ArchiveStream& a, String& s) {
  (void)a;
  (void)s;
  throw Exception("Archive error saving/restoring string type.");
}

// A vector: its size as an int, then each element through operator&.
template <class T>
inline ArchiveStream& operator&(ArchiveStream& a, std::vector<T>& t) {
  if (a.getArchiveState() == ArchiveStream::Save) {
    int size = static_cast<int>(t.size());
    a & size;
    for (int i = 0; i < size; i++) {
      T v = t[i];
      a & v;
    }
  } else {
    int size(0);
    a & size;
    t.resize(size);
    for (int i = 0; i < size; i++) {
      T v;
      a & v;
      t[i] = v;
    }
  }
  a.setCount(a.getCount() + 1);
  return a;
}
