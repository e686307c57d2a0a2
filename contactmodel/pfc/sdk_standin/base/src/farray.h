// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/farray.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once

#include <cstddef>
#include <vector>

#include "base/src/basedef.h"

// Itasca's array with S elements of inline storage (the stand-in keeps them in a std::vector).
// Default-constructed it is EMPTY (size 0).
template <class T, uint64 S = 32>
class FArray {
 public:
  using size_type = uint64;
  FArray() = default;
  size_type size() const { return data_.size(); }
  bool empty() const { return data_.empty(); }
  void push_back(const T& t) { data_.push_back(t); }
  void resize(size_type i, const T& t = T()) { data_.resize(static_cast<std::size_t>(i), t); }
  void clear() { data_.clear(); }
  T& operator[](size_type i) { return data_[static_cast<std::size_t>(i)]; }
  const T& operator[](size_type i) const { return data_[static_cast<std::size_t>(i)]; }
  T& at(size_type i) { return data_.at(static_cast<std::size_t>(i)); }
  const T& at(size_type i) const { return data_.at(static_cast<std::size_t>(i)); }

 private:
  std::vector<T> data_;
};
