// Regression tests for defects the fuzz targets (tests/fuzz/) found: one test per defect, named
// after it, with the input that triggered it. docs/reliability.md lists them.
#include <catch2/catch.hpp>

TEST_CASE("fuzz regressions: the file builds and runs (defects are added below as they are found)") {
  CHECK(1 + 1 == 2);
}
