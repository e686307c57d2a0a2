// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/baseqexception.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <exception>

#include <QtCore/QString>
#include <QtCore/QVariant>

#include "base/src/export.h"

// The exception PFC reports to the user, in the GLOBAL namespace: the message with %1 ... %6
// replaced by the arguments' text (QString::arg), kept in a fixed buffer of 2048 characters
// (longer messages are cut).
class Exception : public std::exception {
 public:
  BASE_EXPORT Exception(const QString& s_, const QVariant& v1 = QVariant(), const QVariant& v2 = QVariant(),
                        const QVariant& v3 = QVariant(), const QVariant& v4 = QVariant(),
                        const QVariant& v5 = QVariant(), const QVariant& v6 = QVariant());
  BASE_EXPORT ~Exception() throw() {}
  BASE_EXPORT virtual const char* what() const throw() { return message_; }
  BASE_EXPORT void setMessage(const QString& s);

 private:
  static const int maxExceptionMessageLength_ = 2048;
  char message_[maxExceptionMessageLength_];
};
