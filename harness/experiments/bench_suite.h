// `harness bench suite`: error against cost, section by section, each point with its settings.
//
//   impacts    two 6.3 mm spheres head on at 1 m/s (undamped, `hertz` convention) against the Hertz
//              closed forms (contact duration, maximum overlap, restitution 1), for 5 to 320 steps
//              per contact time; cost: wall seconds per impact.
//   narrow     1,024 random P3 pairs overlapping by 2.5 um: the Perram-Wertheim tolerance on lambda,
//              warm and cold start, against the depth and normal of a 1e-15 reference; cost: ns per pair.
//   geometry   the two-particle test of P3 (Section 3.1) with exact ellipsoids and with bubble-packed
//              clumps of 5 to 81 pebbles, tip to tip and side by side: the Eq 15 force and Eq 23 shear force against the theory;
//              cost: wall seconds per step of the pair.
//   triaxial   small drained triaxial tests of P3 (100 bodies to 5 % axial strain): the peak q and
//              the mean q/p over 3-5 % at inertial numbers 4e-3 to 5e-4, against a reference at
//              2.5e-4; cost: wall seconds.
//
// Wall times are medians of `repeat` runs on this machine; errors are relative.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hertzmorph/contact_model_mechanical.h"

namespace hertzmorph::experiments {

struct BenchSuiteConfig {
  std::vector<std::string> sections{"impacts", "narrow", "geometry", "triaxial"};
  int repeat = 3;
  std::string scratch_directory = "/tmp";  // for the triaxial runs' own output
};

// The median of timed repetitions (values must not be empty).
double median(std::vector<double> values);

// Throws InputError naming the first section that is not impacts, narrow, geometry or triaxial.
void check_bench_sections(const std::vector<std::string>& sections);

// The sections' points as JSON ({"impacts": [...], ...}); throws InputError on an unknown section.
nlohmann::ordered_json run_bench_suite(const plugin::ContactModelMechanical& prototype, const BenchSuiteConfig& config);

}  // namespace hertzmorph::experiments
