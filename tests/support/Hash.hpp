// A hash for deterministic test data: a function of its argument only, so
// every rank and every partition draws the same numbers.
#pragma once

#include <cstdint>

namespace cubefsi::test {

// splitmix64 finaliser.
inline std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

} // namespace cubefsi::test
