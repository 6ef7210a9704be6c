#pragma once
// Catch2 2.x has no SKIP. Each TEST_CASE runs as its own ctest test (catch_discover_tests), and
// ctest maps exit code 4 to "Skipped" (SKIP_RETURN_CODE in tests/CMakeLists.txt), so a test whose
// input is absent reports itself skipped, visibly, instead of passing silently.
#include <cstdio>
#include <cstdlib>

#define HANDEYE_SKIP(reason)                         \
  do {                                               \
    std::fprintf(stderr, "SKIPPED: %s\n", (reason)); \
    std::fflush(stderr);                             \
    std::_Exit(4);                                   \
  } while (0)
