#pragma once
// Tests that need an optional package (OSMesa, assimp-testmodels) skip
// without it, and ctest reports success. Under CI (CI=true, as CI services
// set it) the same skip is a failure, so that what those tests check cannot
// go untested without anyone noticing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

namespace glanz::test {

inline bool under_ci() {
    const char* ci = std::getenv("CI");
    return ci && std::strcmp(ci, "true") == 0;
}

}  // namespace glanz::test

// SKIP_WITHOUT("package", why);  in a TEST body: GTEST_SKIP, or under CI a
// fatal failure that names the package. `why` is anything that streams.
#define SKIP_WITHOUT(package, why)                                                                  \
    do {                                                                                            \
        if (::glanz::test::under_ci())                                                              \
            FAIL() << "CI=true, and " package " is missing (a skip does not count under CI): " << why; \
        else                                                                                        \
            GTEST_SKIP() << package " is missing: " << why;                                         \
    } while (0)
