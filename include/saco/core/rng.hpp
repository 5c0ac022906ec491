#pragma once
// Fully specified random numbers: std::mt19937_64 is specified bit for bit by the standard;
// the mapping to [0, 1) and the stream derivation are saco's own, so a seed gives the same
// numbers on every platform and standard library.

#include <cstdint>
#include <random>

namespace saco {

/// splitmix64 finaliser: a bijective mixer used to derive independent stream seeds.
constexpr std::uint64_t mix64(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/// Seed of the stream for (seed, a, b), e.g. (run seed, iteration, ant): results do not depend
/// on which thread runs which ant.
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0) {
    return mix64(mix64(mix64(seed) ^ a) ^ (b * 0xd1342543de82ef95ULL));
}

class Rng {
  public:
    explicit Rng(std::uint64_t seed = 1) : engine_(seed) {}
    void reseed(std::uint64_t seed) { engine_.seed(seed); }
    std::uint64_t next_u64() { return engine_(); }
    /// Uniform in [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
    /// Uniform integer in [0, n), n > 0 (Lemire's multiply-shift, slight bias below 2^-64 n).
    std::uint64_t below(std::uint64_t n) {
        __extension__ using U128 = unsigned __int128;
        return static_cast<std::uint64_t>((static_cast<U128>(engine_()) * n) >> 64);
    }

  private:
    std::mt19937_64 engine_;
};

}  // namespace saco
