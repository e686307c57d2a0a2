// STAND-IN, not Itasca's code: written for hertzmorph (contactmodel/pfc/) from the published
// signatures of Itasca's PFC 7 plug-in SDK header "base/src/vect.h". It declares what the hertzmorph adapter
// and its contract test reach, with the SDK's signatures and the SDK's behaviour where that can
// bite (see docs/pfc.md, "The stand-in SDK"). In Itasca's plug-in project the SDK's real header
// at this same include path is used instead and this file is not compiled.
#pragma once


#include <cmath>
#include <algorithm>

#include <QtCore/QMetaType>
#include <QtCore/QtNumeric>

// Itasca's fixed-size vectors: x()/y()/z() read, rx()/ry()/rz() write, dof(i)/rdof(i) by index,
// operator| is the dot product and operator& the cross product (3D). The SDK's default
// constructor leaves the components uninitialised; the stand-in fills them with NaN so that a
// use shows.
template <class T>
class Vector2 {
 public:
  Vector2() : v_{T(qQNaN()), T(qQNaN())} {}
  explicit Vector2(const T& fill) : v_{fill, fill} {}
  Vector2(const T& x, const T& y) : v_{x, y} {}
  const T& x() const { return v_[0]; }
  const T& y() const { return v_[1]; }
  T& rx() { return v_[0]; }
  T& ry() { return v_[1]; }
  const T& dof(unsigned i) const { return v_[i]; }
  T& rdof(unsigned i) { return v_[i]; }
  void fill(const T& d) { v_[0] = v_[1] = d; }
  T mag2() const { return v_[0] * v_[0] + v_[1] * v_[1]; }
  T mag() const { return std::sqrt(mag2()); }
  bool operator==(const Vector2& o) const { return v_[0] == o.v_[0] && v_[1] == o.v_[1]; }
  bool operator!=(const Vector2& o) const { return !(*this == o); }
  Vector2 operator+(const Vector2& o) const { return {v_[0] + o.v_[0], v_[1] + o.v_[1]}; }
  Vector2 operator-(const Vector2& o) const { return {v_[0] - o.v_[0], v_[1] - o.v_[1]}; }
  Vector2 operator*(const T& d) const { return {v_[0] * d, v_[1] * d}; }
  Vector2 operator/(const T& d) const { return {v_[0] / d, v_[1] / d}; }
  T operator|(const Vector2& o) const { return v_[0] * o.v_[0] + v_[1] * o.v_[1]; }

 private:
  T v_[2];
};

template <class T>
class Vector3 {
 public:
  Vector3() : v_{T(qQNaN()), T(qQNaN()), T(qQNaN())} {}
  explicit Vector3(const T& fill) : v_{fill, fill, fill} {}
  Vector3(const T& x, const T& y, const T& z) : v_{x, y, z} {}
  const T& x() const { return v_[0]; }
  const T& y() const { return v_[1]; }
  const T& z() const { return v_[2]; }
  T& rx() { return v_[0]; }
  T& ry() { return v_[1]; }
  T& rz() { return v_[2]; }
  const T& dof(unsigned i) const { return v_[i]; }
  T& rdof(unsigned i) { return v_[i]; }
  void fill(const T& d) { v_[0] = v_[1] = v_[2] = d; }
  T mag2() const { return v_[0] * v_[0] + v_[1] * v_[1] + v_[2] * v_[2]; }
  T mag() const { return std::sqrt(mag2()); }
  T fsum() const { return std::abs(v_[0]) + std::abs(v_[1]) + std::abs(v_[2]); }
  T maxComp() const { return std::max(v_[0], std::max(v_[1], v_[2])); }
  Vector3 abs() const { return {std::abs(v_[0]), std::abs(v_[1]), std::abs(v_[2])}; }
  // The unit vector; the zero vector stays zero.
  Vector3 unit() const {
    const T m = mag();
    return m > T(0) ? *this / m : Vector3(T(0));
  }
  bool operator==(const Vector3& o) const { return v_[0] == o.v_[0] && v_[1] == o.v_[1] && v_[2] == o.v_[2]; }
  bool operator!=(const Vector3& o) const { return !(*this == o); }
  Vector3 operator-() const { return {-v_[0], -v_[1], -v_[2]}; }
  Vector3 operator+(const Vector3& o) const { return {v_[0] + o.v_[0], v_[1] + o.v_[1], v_[2] + o.v_[2]}; }
  Vector3 operator-(const Vector3& o) const { return {v_[0] - o.v_[0], v_[1] - o.v_[1], v_[2] - o.v_[2]}; }
  Vector3 operator*(const T& d) const { return {v_[0] * d, v_[1] * d, v_[2] * d}; }
  Vector3 operator/(const T& d) const { return {v_[0] / d, v_[1] / d, v_[2] / d}; }
  Vector3& operator+=(const Vector3& o) { return *this = *this + o; }
  Vector3& operator-=(const Vector3& o) { return *this = *this - o; }
  Vector3& operator*=(const T& d) { return *this = *this * d; }
  Vector3& operator/=(const T& d) { return *this = *this / d; }
  T operator|(const Vector3& o) const { return v_[0] * o.v_[0] + v_[1] * o.v_[1] + v_[2] * o.v_[2]; }
  Vector3 operator&(const Vector3& o) const {
    return {v_[1] * o.v_[2] - v_[2] * o.v_[1], v_[2] * o.v_[0] - v_[0] * o.v_[2], v_[0] * o.v_[1] - v_[1] * o.v_[0]};
  }

 private:
  T v_[3];
};

template <class T>
Vector3<T> operator*(const T& d, const Vector3<T>& v) {
  return v * d;
}

using DVect2 = Vector2<double>;
using DVect3 = Vector3<double>;
using DAVect3 = DVect3;  // 3D angular vectors are ordinary 3-vectors

Q_DECLARE_METATYPE(DVect2)
Q_DECLARE_METATYPE(DVect3)
