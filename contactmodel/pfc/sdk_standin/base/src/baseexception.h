// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 3D plug-in SDK header "base/src/baseexception.h". It declares only what the
// hertzmorph adapter and its contract test use, so that the adapter compiles and runs here
// without a PFC licence. In Itasca's plug-in project the SDK's real header at this same include
// path is used instead and this file is not compiled. See docs/pfc.md.
#pragma once

#include <exception>
#include <string>

#include "base/src/baseqt.h"

namespace itasca {
// The exception PFC reports to the user: the message is shown as the command's error.
// Itasca's constructor takes a message with %1, %2 ... placeholders filled by the arguments.
class Exception : public std::exception {
 public:
  explicit Exception(const QString& message) : message_(message), utf8_(message.toStdString()) {}
  Exception(const QString& message, const QString& arg1)
      : Exception(QString(message).replace("%1", arg1)) {}
  const char* what() const noexcept override { return utf8_.c_str(); }
  const QString& message() const { return message_; }

 private:
  QString message_;
  std::string utf8_;
};
}  // namespace itasca
