// Saturating arithmetic for sizes read from files: a hostile offset or count sticks at the
// maximum and fails the bounds check instead of wrapping around and passing it.
#pragma once

#include <cstdint>
#include <limits>

namespace scene {

inline std::uint64_t add_sat(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r;
    return __builtin_add_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

inline std::uint64_t mul_sat(std::uint64_t a, std::uint64_t b) {
    std::uint64_t r;
    return __builtin_mul_overflow(a, b, &r) ? std::numeric_limits<std::uint64_t>::max() : r;
}

}  // namespace scene
