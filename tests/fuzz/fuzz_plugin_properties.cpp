// Fuzzes the contact model's plugin surface (contactmodel/hertzmorph_model.cpp): the input is a
// sequence of operations on one model made as a host makes it (createInstance, clone, copy):
// setProperty (index 0-30, any PropertyValue alternative: raw doubles give NaN, infinities, huge,
// denormal and negative values), getProperty, getPropertyIndex (arbitrary names), validate and
// forceDisplacementLaw with an arbitrary, evolving ContactState (gap, increments, curvatures,
// surface points, shear axes, effective mass, flags) and timestep, resetForcesAndMoments, energies,
// propagateStateInformation, copy, and archive/restore into a clone.
//
// Invariants (any violation aborts; so does any exception other than hertzmorph::InputError):
//   - a call that throws InputError leaves archive() unchanged (the interface's contract);
//   - a setProperty that succeeds is read back by getProperty, and a shape it took is one Eq 5
//     (semi_axes_eq5, which validate uses) accepts, or no shape (D_e = 0);
//   - getPropertyIndex returns 0 or the index of exactly that name;
//   - after forceDisplacementLaw returns true: the force, the stiffnesses, every read-only result
//     and the energies are finite; after it returns false (or a reset) the force is zero;
//   - archive() restores into a fresh clone, which archives to the same text.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>

#include "fuzz_input.h"
#include "hertzmorph/ellipsoid.h"
#include "hertzmorph/input_error.h"
#include "hertzmorph_model.h"

extern "C" void* createInstance();  // contactmodel/plugin_exports.cpp

using namespace hertzmorph;
using namespace hertzmorph::plugin;
using hertzmorph::fuzz::Input;

namespace {

struct Owned {
  ContactModelMechanical* model;
  ~Owned() { model->destroy(); }
};

PropertyValue any_value(Input& in) {
  switch (in.byte() % 6) {
    case 0: return in.flag();
    case 1: {
      if (in.flag()) return static_cast<long long>(in.u64());
      return static_cast<long long>(static_cast<int>(in.byte() % 6) - 2);  // -2 .. 3
    }
    case 2:
    case 3: return in.number();
    case 4: {
      static const char* kNames[] = {"paper", "hertz", "elliptic", "", "Paper", "elliptic "};
      if (in.flag()) return std::string(kNames[in.byte() % 6]);
      return in.text(16);
    }
    default: {
      const double x = in.number(), y = in.number(), z = in.number();
      return Eigen::Vector3d(x, y, z);
    }
  }
}

double as_double(const PropertyValue& value) { return std::get<double>(value); }

Eigen::Vector3d any_vector(Input& in) {
  const double x = in.number(), y = in.number(), z = in.number();
  return {x, y, z};
}

Eigen::Matrix3d rotation(Input& in) {
  Eigen::Quaterniond q(static_cast<std::int16_t>(in.u16()), static_cast<std::int16_t>(in.u16()),
                       static_cast<std::int16_t>(in.u16()), static_cast<std::int16_t>(in.u16()));
  if (q.norm() == 0.0) return Eigen::Matrix3d::Identity();
  return q.normalized().toRotationMatrix();
}

LocalAxes any_axes(Input& in) {
  LocalAxes axes;
  if (in.flag()) {
    const Eigen::Matrix3d r = rotation(in);
    axes.normal = r.col(0);
    axes.shear_s = r.col(1);
    axes.shear_t = r.col(2);
  } else {
    axes.normal = any_vector(in);
    axes.shear_s = any_vector(in);
    axes.shear_t = any_vector(in);
  }
  return axes;
}

// A point on end `end`'s ellipsoid (the model's shape properties) with tangent shear axes, so
// that the shape code paths are reached; raw values otherwise.
void surface_geometry(Input& in, const ContactModelMechanical& model, int end, EndGeometry& geometry) {
  const std::string suffix = end == 0 ? "_1" : "_2";
  try {
    const ShapeParameters shape{as_double(model.getProperty(model.getPropertyIndex("aspect_ratio" + suffix))),
                                as_double(model.getProperty(model.getPropertyIndex("sphericity" + suffix))),
                                as_double(model.getProperty(model.getPropertyIndex("equivalent_diameter" + suffix)))};
    const SemiAxes axes = semi_axes_eq5(shape);
    const double polar = in.unit16() * kPi, azimuth = in.unit16() * 2.0 * kPi, turn = in.unit16() * 2.0 * kPi;
    const Eigen::Vector3d p = surface_point(axes, polar, azimuth);
    const Eigen::Vector3d n = outward_normal(axes, p);
    const Eigen::Vector3d helper = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d s0 = n.cross(helper).normalized(), t0 = n.cross(s0);
    geometry.surface_point_body = p;
    geometry.has_surface_point = true;
    geometry.shear_s_body = std::cos(turn) * s0 + std::sin(turn) * t0;
    geometry.shear_t_body = n.cross(geometry.shear_s_body);
    geometry.has_shear_axes = true;
  } catch (const std::exception& error) {  // no shape set (D_e = 0): a raw point
    if (!hertzmorph::fuzz::is_refusal(error)) throw;
    geometry.surface_point_body = any_vector(in);
    geometry.has_surface_point = in.flag();
  }
}

void edit_state(Input& in, const ContactModelMechanical& model, ContactState& state, double& timestep) {
  EndGeometry* ends[2] = {&state.end1, &state.end2};
  const std::uint8_t field = in.byte() % 14;
  EndGeometry& end = *ends[field & 1];
  switch (field) {
    case 0: state.gap = in.number(); break;
    case 1: state.gap = -in.unit16() * std::pow(10.0, -3.0 - in.byte() % 6); break;  // a plausible overlap
    case 2: state.relative_translation_increment = any_vector(in); break;
    case 3: {  // a plausible step
      const double x = in.unit16() - 0.5, y = in.unit16() - 0.5, z = in.unit16() - 0.5;
      state.relative_translation_increment = Eigen::Vector3d(x, y, z) * 1e-6;
      break;
    }
    case 4: state.relative_rotation_increment = any_vector(in); break;
    case 5: {
      const double k = std::pow(10.0, in.byte() % 7);
      state.effective_mass = std::pow(10.0, -static_cast<double>(in.byte() % 9));
      timestep = 1e-8 * k;
      break;
    }
    case 6:
    case 7: end.principal_curvature[0] = in.number(); end.principal_curvature[1] = in.number(); break;
    case 8:
    case 9: surface_geometry(in, model, field & 1, end); break;
    case 10:
    case 11:
      end.shear_s_body = any_vector(in);
      end.shear_t_body = any_vector(in);
      end.has_shear_axes = in.flag();
      break;
    case 12: state.effective_mass = in.number(); break;
    default:
      state.energy_tracking = in.flag();
      state.activated = in.flag();
      if (in.flag()) timestep = in.number();
      break;
  }
}

// Valid starting points, so that most inputs get past validation quickly.
void preset(Input& in, ContactModelMechanical& model, ContactState& state) {
  static const char* kConventions[] = {"paper", "hertz", "elliptic"};
  const auto set = [&model](const char* name, const PropertyValue& value) {
    model.setProperty(model.getPropertyIndex(name), value);
  };
  set("convention", std::string(kConventions[in.byte() % 3]));
  for (const char* name : {"young_modulus_1", "young_modulus_2"}) set(name, 1e10);
  for (const char* name : {"poisson_ratio_1", "poisson_ratio_2"}) set(name, 0.3);
  set("friction", 0.3);
  set("normal_damping_ratio", 0.02);
  set("shear_damping_ratio", 0.02);
  const std::uint8_t shape = in.byte();
  if (shape & 1) {  // P3 on both ends
    for (const char* suffix : {"_1", "_2"}) {
      set((std::string("aspect_ratio") + suffix).c_str(), 0.5);
      set((std::string("sphericity") + suffix).c_str(), 0.25);
      set((std::string("equivalent_diameter") + suffix).c_str(), 0.0063);
    }
  }
  for (EndGeometry* end : {&state.end1, &state.end2}) end->principal_curvature[0] = end->principal_curvature[1] = 500.0;
  state.gap = -1e-6;
  state.effective_mass = 1e-4;
}

// A shape that setProperty took is one validate takes: no shape (D_e = 0) or one Eq 5 accepts.
void check_shape_usable(const ContactModelMechanical& model, int end) {
  const std::string suffix = end == 0 ? "_1" : "_2";
  const ShapeParameters shape{as_double(model.getProperty(model.getPropertyIndex("aspect_ratio" + suffix))),
                              as_double(model.getProperty(model.getPropertyIndex("sphericity" + suffix))),
                              as_double(model.getProperty(model.getPropertyIndex("equivalent_diameter" + suffix)))};
  if (shape.equivalent_diameter == 0.0) return;
  try {
    (void)semi_axes_eq5(shape);
  } catch (const std::exception& error) {
    hertzmorph::fuzz::fail("a shape setProperty took is valid for Eq 5", error.what());
  }
}

void check_finite_results(const ContactModelMechanical& model) {
  const Eigen::Vector3d force = model.getForce();
  HERTZMORPH_FUZZ_CHECK(force.allFinite(), model.archive());
  const EffectiveStiffness k = model.getEffectiveTranslationalStiffness();
  HERTZMORPH_FUZZ_CHECK(std::isfinite(k.normal) && std::isfinite(k.shear) && k.normal >= 0.0 && k.shear >= 0.0,
                        model.archive());
  const unsigned count = static_cast<unsigned>(split_names(model.getProperties()).size());
  for (unsigned i = 1; i <= count; ++i) {
    if (!model.getPropertyReadOnly(i)) continue;
    const PropertyValue value = model.getProperty(i);
    if (const auto* d = std::get_if<double>(&value)) HERTZMORPH_FUZZ_CHECK(std::isfinite(*d), std::to_string(i));
    if (const auto* v = std::get_if<Eigen::Vector3d>(&value)) HERTZMORPH_FUZZ_CHECK(v->allFinite(), std::to_string(i));
  }
  for (unsigned i = 1; i <= 3; ++i) HERTZMORPH_FUZZ_CHECK(std::isfinite(model.getEnergy(i)), std::to_string(i));
}

void check_round_trip(const ContactModelMechanical& model) {
  const std::string archived = model.archive();
  Owned copy{model.clone()};
  try {
    copy.model->restore(archived);
  } catch (const std::exception& error) {
    hertzmorph::fuzz::fail("archive() restores", std::string(error.what()) + "\n" + archived);
  }
  HERTZMORPH_FUZZ_CHECK(copy.model->archive() == archived, archived);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in(data, size);
  Owned prototype{static_cast<ContactModelMechanical*>(createInstance())};
  Owned model{prototype.model->clone()};
  model.model->copy(*prototype.model);
  Owned other{prototype.model->clone()};  // the "old" model for propagateStateInformation
  ContactModelMechanical& m = *model.model;
  ContactState state;
  double timestep = 1e-8;

  for (int operation = 0; operation < 256 && !in.exhausted(); ++operation) {
    const std::uint8_t op = in.byte() % 13;
    const bool may_change = op == 0 || op == 3 || op == 4 || op == 6 || op == 9 || op == 11;  // and may throw
    const std::string before = may_change ? m.archive() : std::string();
    try {
      switch (op) {
        case 0: {
          const unsigned index = in.byte() % 31;
          const PropertyValue value = any_value(in);
          m.setProperty(index, value);
          const PropertyValue back = m.getProperty(index);
          if (std::holds_alternative<std::string>(value) || std::holds_alternative<bool>(value))
            HERTZMORPH_FUZZ_CHECK(back == value, std::to_string(index));
          else if (const auto* i = std::get_if<long long>(&value); i && std::holds_alternative<long long>(back))
            HERTZMORPH_FUZZ_CHECK(back == value, std::to_string(index));
          else if (i)
            HERTZMORPH_FUZZ_CHECK(as_double(back) == static_cast<double>(*i), std::to_string(index));
          else
            HERTZMORPH_FUZZ_CHECK(back == value, std::to_string(index));
          if (index >= 11 && index <= 16) check_shape_usable(m, index <= 13 ? 0 : 1);
          break;
        }
        case 1: (void)m.getProperty(in.byte() % 31); (void)m.getPropertyReadOnly(in.byte() % 31); break;
        case 2: {
          const std::string name = in.text(24);
          const unsigned index = m.getPropertyIndex(name);
          if (index != 0) {
            const auto names = split_names(m.getProperties());
            HERTZMORPH_FUZZ_CHECK(index <= names.size() && names[index - 1] == name, name);
          }
          break;
        }
        case 3: (void)m.validate(state, timestep); break;
        case 4:
          if (m.forceDisplacementLaw(state, timestep)) {
            check_finite_results(m);
          } else {
            HERTZMORPH_FUZZ_CHECK(m.getForce().isZero(0.0), m.archive());
          }
          break;
        case 5:
          m.resetForcesAndMoments();
          HERTZMORPH_FUZZ_CHECK(m.getForce().isZero(0.0), m.archive());
          break;
        case 6: {
          const unsigned index = in.byte() % 5;
          if (in.flag()) m.setEnergy(index, in.number());
          (void)m.getEnergy(index);
          (void)m.getEnergyAccumulate(index);
          break;
        }
        case 7: check_round_trip(m); break;
        case 8: {
          other.model->copy(m);
          const unsigned count = static_cast<unsigned>(split_names(m.getProperties()).size());
          for (unsigned i = 1; i <= count; ++i)
            if (!m.getPropertyReadOnly(i)) HERTZMORPH_FUZZ_CHECK(other.model->getProperty(i) == m.getProperty(i), "");
          break;
        }
        case 9: {
          const LocalAxes old_axes = any_axes(in), new_axes = any_axes(in);
          if (in.flag()) other.model->restore(m.archive());
          m.propagateStateInformation(*other.model, old_axes, new_axes);
          break;
        }
        case 10: edit_state(in, m, state, timestep); break;
        case 11: {
          const double x = in.number(), y = in.number(), z = in.number();
          m.setForce(Eigen::Vector3d(x, y, z), state.gap);  // the law's next step (op 4) checks the results
          break;
        }
        default: preset(in, m, state); break;
      }
    } catch (const std::exception& error) {
      if (!hertzmorph::fuzz::is_refusal(error)) throw;  // uncaught: the fuzzer reports it
      HERTZMORPH_FUZZ_CHECK(!may_change || m.archive() == before, "operation " + std::to_string(op));
    }
  }
  check_round_trip(m);
  return 0;
}
