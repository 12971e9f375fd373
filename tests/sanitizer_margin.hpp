// How much slower than Release the tests may take a timed behaviour: the latency bounds of the real-time
// tests are multiplied by it. ASan + UBSan builds run several times slower, and CI marks them with the
// environment variable HOLOPLAN_UNDER_SANITIZER=1 (scripts/holoplan.sh); a sanitizer build run without
// it is recognised by the compiler's own macros.
#pragma once
#include <cstdlib>
#include <cstring>

namespace holoplan::testing {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizerBuild = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kSanitizerBuild = true;
#else
constexpr bool kSanitizerBuild = false;
#endif
#else
constexpr bool kSanitizerBuild = false;
#endif

inline bool under_sanitizer() {
  const char* flag = std::getenv("HOLOPLAN_UNDER_SANITIZER");
  return kSanitizerBuild || (flag != nullptr && std::strcmp(flag, "1") == 0);
}

/// 1 in Release, 4 under the sanitizers.
inline double latency_margin() { return under_sanitizer() ? 4.0 : 1.0; }

}  // namespace holoplan::testing
