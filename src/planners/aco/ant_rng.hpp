#pragma once
// Per-ant random stream: xoshiro256** seeded by splitmix64 from derive_seed(seed, iteration,
// ant). Seeding mt19937_64 per ant (saco::Rng) costs more than a whole ant walk on the paper's
// maps; xoshiro is fully specified too, so a seed still means the same numbers everywhere.

#include <bit>
#include <cstdint>

#include "saco/core/rng.hpp"

namespace saco::aco::detail {

class AntRng {
  public:
    explicit AntRng(std::uint64_t seed) {
        for (auto& w : s_) {
            seed += 0x9e3779b97f4a7c15ULL;
            w = mix64(seed);
        }
    }
    std::uint64_t next() {
        const std::uint64_t result = std::rotl(s_[1] * 5, 7) * 9;
        const std::uint64_t t = s_[1] << 17;
        s_[2] ^= s_[0];
        s_[3] ^= s_[1];
        s_[1] ^= s_[2];
        s_[0] ^= s_[3];
        s_[2] ^= t;
        s_[3] = std::rotl(s_[3], 45);
        return result;
    }
    /// Uniform in [0, 1) with 53 random bits.
    double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
    /// Uniform in [0, n) (Lemire's multiply-shift).
    std::uint64_t below(std::uint64_t n) {
        __extension__ using U128 = unsigned __int128;
        return static_cast<std::uint64_t>((static_cast<U128>(next()) * n) >> 64);
    }

  private:
    std::uint64_t s_[4];
};

}  // namespace saco::aco::detail
