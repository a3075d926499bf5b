// The scene's random numbers: splitmix64, the same sequence on every machine and standard library
// (no std distribution, whose output differs between them).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace scene {

struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    // In [lo, hi), from the top 53 bits.
    double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1.0p-53; }
    glm::dvec3 uniform(glm::dvec3 lo, glm::dvec3 hi) {
        const double x = uniform(lo.x, hi.x), y = uniform(lo.y, hi.y), z = uniform(lo.z, hi.z);
        return {x, y, z};
    }
};

}  // namespace scene
