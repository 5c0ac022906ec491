// saco::experiment::stats against published values and R. R figures were computed with R 4.2.2
// (Debian bookworm's r-base-core) and exactRankTests 0.8-35 (r-cran-exactranktests); the
// calls are quoted beside each value so they can be rerun.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "saco/statistics/statistics.hpp"

namespace saco::experiment::stats {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Newcombe (1998), Table I, method 3 (Wilson score, no continuity correction); the same to all
// digits printed as R's prop.test(k, n, correct = FALSE)$conf.int.
TEST(StatisticsWilson, NewcombeTableOne) {
    struct Case {
        std::size_t k, n;
        double low, high;
    };
    const Case cases[] = {{81, 263, 0.255288519878274, 0.366209576982800},
                          {15, 148, 0.0623863995307363, 0.1604872417233080},
                          {0, 20, 0.0, 0.161125158052819},
                          {1, 29, 0.00611321429276266, 0.17175521879320282}};
    for (const Case& c : cases) {
        const Interval ci = wilson_interval(c.k, c.n);
        EXPECT_NEAR(ci.low, c.low, 1e-12) << c.k << "/" << c.n;
        EXPECT_NEAR(ci.high, c.high, 1e-12) << c.k << "/" << c.n;
    }
    // The four-digit figures as Newcombe prints them.
    EXPECT_NEAR(wilson_interval(81, 263).low, 0.2553, 5e-5);
    EXPECT_NEAR(wilson_interval(81, 263).high, 0.3662, 5e-5);
}

TEST(StatisticsWilson, EdgesOfTheRange) {
    // 19 of 20 and 29 of 29: R's prop.test(correct = FALSE).
    EXPECT_NEAR(wilson_interval(19, 20).low, 0.763868806553258, 1e-12);
    EXPECT_NEAR(wilson_interval(19, 20).high, 0.991118551199205, 1e-12);
    EXPECT_NEAR(wilson_interval(29, 29).low, 0.883030201500259, 1e-12);
    EXPECT_EQ(wilson_interval(29, 29).high, 1.0);
    EXPECT_EQ(wilson_interval(0, 0).low, 0.0);
    EXPECT_EQ(wilson_interval(0, 0).high, 1.0);
    EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
}

TEST(StatisticsMedian, OddEvenAndInfinite) {
    EXPECT_EQ(median({3, 1, 2}), 2.0);
    EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
    EXPECT_EQ(median({1, kInf, 2}), 2.0);         // one failure of three: a solved run's value
    EXPECT_EQ(median({1, kInf, 2, kInf}), kInf);  // half failed: the median run failed
    EXPECT_EQ(median({kInf, kInf}), kInf);
    EXPECT_TRUE(std::isnan(median({})));
}

TEST(StatisticsBootstrap, UniformBelowIsSpecifiedBitForBit) {
    // The C++ standard fixes mt19937_64's output ([rand.predef]: the 10000th draw of a
    // default-constructed engine is 9981545732273789042); this pins the mapping on top of it.
    std::mt19937_64 check;
    check.discard(9999);
    EXPECT_EQ(check(), 9981545732273789042ULL);
    std::mt19937_64 rng(5489);
    std::vector<std::uint64_t> got;
    for (int i = 0; i < 8; ++i) got.push_back(uniform_below(rng, 10));
    // floor(x * 10 / 2^64) of the engine's first outputs from its default seed 5489.
    std::mt19937_64 raw(5489);
    for (int i = 0; i < 8; ++i) {
        __extension__ using U128 = unsigned __int128;
        EXPECT_EQ(got[i], static_cast<std::uint64_t>((static_cast<U128>(raw()) * 10) >> 64));
    }
    std::mt19937_64 one(1);
    for (int i = 0; i < 100; ++i) EXPECT_EQ(uniform_below(one, 1), 0u);
    EXPECT_THROW(uniform_below(one, 0), std::invalid_argument);
}

TEST(StatisticsBootstrap, DeterministicAndOrderFree) {
    std::vector<double> v;
    for (int i = 1; i <= 20; ++i) v.push_back(double((i * 37) % 23));
    const Interval a = bootstrap_median_interval(v);
    std::vector<double> shuffled(v.rbegin(), v.rend());
    const Interval b = bootstrap_median_interval(shuffled);
    EXPECT_EQ(a.low, b.low);
    EXPECT_EQ(a.high, b.high);
    const double med = median(v);
    EXPECT_LE(a.low, med);
    EXPECT_GE(a.high, med);
    EXPECT_LT(a.low, a.high);
    // Pinned (saco's own output, not an external reference): any change to the seed, the
    // integer mapping or the percentile rule shows here. Midpoints of data values, so exact.
    EXPECT_EQ(a.low, 6.5);
    EXPECT_EQ(a.high, 15.5);
    // Another seed moves the resamples (and usually the bounds) but not the point estimate.
    const Interval c = bootstrap_median_interval(v, 2000, 1);
    EXPECT_LE(c.low, med);
    EXPECT_GE(c.high, med);
}

// The counting shortcut of bootstrap_median_interval against the plain algorithm: draw n sorted
// positions with the same generator, sort the resample, take its median; the 50th and 1951st of
// the 2000 sorted medians.
TEST(StatisticsBootstrap, MatchesThePlainPercentileBootstrap) {
    for (const std::vector<double>& v :
         {std::vector<double>{3.5, 1, 4, 1, 5, 9, 2, 6, 5, 3, 5},
          std::vector<double>{10, 11, 12, 13, 14, 15, kInf, kInf, kInf, kInf},
          std::vector<double>{2.25, 7.5}}) {
        std::vector<double> sorted = v;
        std::sort(sorted.begin(), sorted.end());
        std::mt19937_64 rng(kBootstrapSeed);
        std::vector<double> medians;
        for (int b = 0; b < 2000; ++b) {
            std::vector<double> s;
            for (std::size_t i = 0; i < v.size(); ++i) {
                s.push_back(sorted[uniform_below(rng, v.size())]);
            }
            medians.push_back(median(s));
        }
        std::sort(medians.begin(), medians.end());
        const Interval ci = bootstrap_median_interval(v);
        EXPECT_EQ(ci.low, medians[49]);
        EXPECT_EQ(ci.high, medians[1950]);
    }
}

TEST(StatisticsBootstrap, DegenerateAndFailedRuns) {
    const Interval one = bootstrap_median_interval({3.25});
    EXPECT_EQ(one.low, 3.25);
    EXPECT_EQ(one.high, 3.25);
    const Interval same = bootstrap_median_interval({2, 2, 2, 2});
    EXPECT_EQ(same.low, 2.0);
    EXPECT_EQ(same.high, 2.0);
    const Interval none = bootstrap_median_interval({});
    EXPECT_TRUE(std::isnan(none.low));
    EXPECT_TRUE(std::isnan(none.high));
    // 4 failures of 10: the median is finite, but many resamples draw 5 or more failures, so
    // the upper bound is +inf (never NaN).
    const std::vector<double> runs = {10, 11, 12, 13, 14, 15, kInf, kInf, kInf, kInf};
    EXPECT_EQ(median(runs), 14.5);
    const Interval ci = bootstrap_median_interval(runs);
    EXPECT_TRUE(std::isfinite(ci.low));
    EXPECT_EQ(ci.high, kInf);
    // No failure at all: the upper bound is finite.
    EXPECT_TRUE(std::isfinite(bootstrap_median_interval({10, 11, 12, 13, 14, 15}).high));
    EXPECT_THROW(bootstrap_median_interval({1, 2}, 0), std::invalid_argument);
    EXPECT_THROW(bootstrap_median_interval({1, std::nan("")}), std::invalid_argument);
}

// R's ?wilcox.test example: Hollander & Wolfe (1973), p. 29f, depression scale before (x) and
// after (y) a tranquilizer. wilcox.test(x, y, paired = TRUE): V = 40, p-value = 0.0390625
// (exact: 2 * 10 / 2^9).
TEST(StatisticsWilcoxon, HollanderWolfeDepressionExample) {
    const std::vector<double> x = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
    const std::vector<double> y = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};
    const WilcoxonResult r = wilcoxon_signed_rank(x, y);
    EXPECT_EQ(r.n, 9u);
    EXPECT_EQ(r.zeros, 0u);
    EXPECT_TRUE(r.exact);
    EXPECT_DOUBLE_EQ(r.w_plus, 40.0);
    EXPECT_NEAR(r.p, 0.0390625, 1e-12);
    // The other way round: W+ = 45 - 40, same two-sided p.
    const WilcoxonResult s = wilcoxon_signed_rank(y, x);
    EXPECT_DOUBLE_EQ(s.w_plus, 5.0);
    EXPECT_NEAR(s.p, 0.0390625, 1e-12);
}

// Ties and zeros, exact. exactRankTests::wilcox.exact(e, exact = TRUE): V = 46,
// p-value = 0.05859375 (it drops the zeros too: the same on e[e != 0]). R's own wilcox.test
// falls back to the normal approximation here (p = 0.0657).
TEST(StatisticsWilcoxon, ExactWithMidranksAndZeros) {
    const std::vector<double> e = {1.5, -0.5, 2.0, 2.0, -2.0, 0, 3.5, 1.5, 4.0, -1.0, 0, 2.5};
    const WilcoxonResult r = wilcoxon_signed_rank(e);
    EXPECT_EQ(r.n, 10u);
    EXPECT_EQ(r.zeros, 2u);
    EXPECT_TRUE(r.exact);
    EXPECT_DOUBLE_EQ(r.w_plus, 46.0);
    EXPECT_NEAR(r.p, 0.05859375, 1e-12);
}

// The dynamic programme against brute force over all 2^n sign patterns, with midranks.
TEST(StatisticsWilcoxon, ExactMatchesEnumeration) {
    const std::vector<double> d = {1, -1, 2, 2, -2, 3, 5, -5, 5, 7, 8, -9, 9};
    const WilcoxonResult r = wilcoxon_signed_rank(d);
    // Midranks of |d| by hand: 1,1 -> 1.5; 2,2,2 -> 4; 3 -> 6; 5,5,5 -> 8; 7 -> 10; 8 -> 11;
    // 9,9 -> 12.5.
    const std::vector<double> rank = {1.5, 1.5, 4, 4, 4, 6, 8, 8, 8, 10, 11, 12.5, 12.5};
    double w = 0;
    for (std::size_t i = 0; i < d.size(); ++i) w += d[i] > 0 ? rank[i] : 0.0;
    EXPECT_DOUBLE_EQ(r.w_plus, w);
    const double mean = 13.0 * 14.0 / 4.0;
    std::size_t extreme = 0;
    const std::size_t patterns = std::size_t{1} << d.size();
    for (std::size_t mask = 0; mask < patterns; ++mask) {
        double s = 0;
        for (std::size_t i = 0; i < d.size(); ++i) s += ((mask >> i) & 1) ? rank[i] : 0.0;
        extreme += w > mean ? s >= w : s <= w;
    }
    EXPECT_NEAR(r.p, std::min(1.0, 2.0 * double(extreme) / double(patterns)), 1e-15);
}

// Infinite differences (a failed run on one side) rank above every finite one and tie among
// themselves. exactRankTests::wilcox.exact(g[g != 0], exact = TRUE) with the infinities of f
// replaced by +-1e6: V = 58.5, p-value = 0.13037109375.
TEST(StatisticsWilcoxon, InfiniteDifferencesTieAtTheTop) {
    const std::vector<double> f = {1.5,   -0.5, kInf, 2.0, -2.0, 0,  kInf,
                                   -kInf, 3.5,  1.5,  4.0, -1.0, 2.5};
    const WilcoxonResult r = wilcoxon_signed_rank(f);
    EXPECT_EQ(r.n, 12u);
    EXPECT_DOUBLE_EQ(r.w_plus, 58.5);
    EXPECT_NEAR(r.p, 0.13037109375, 1e-12);
    // Paired form: both runs failed = a tie (dropped), one failed = an infinite difference.
    const std::vector<double> a = {kInf, kInf, 3.0, 4.0};
    const std::vector<double> b = {kInf, 2.0, kInf, 1.0};
    const WilcoxonResult p = wilcoxon_signed_rank(a, b);
    EXPECT_EQ(p.zeros, 1u);
    EXPECT_EQ(p.n, 3u);
    EXPECT_DOUBLE_EQ(p.w_plus, 2.5 + 1.0);  // +inf ranks 2.5 (tied with -inf), 4 - 1 ranks 1
}

// Normal approximation with ties and zeros (58 non-zero of 64, over the exact limit):
// wilcox.test(d, exact = FALSE, correct = TRUE) with d = ((1:64 * 7) %% 11) - 3:
// V = 1425, p-value = 9.88109852308355e-06. With c(d, Inf, Inf, -Inf): V = 1545,
// p-value = 1.59889586299e-05 (R ranks the infinities as one tie group too).
TEST(StatisticsWilcoxon, NormalApproximationWithTiesMatchesR) {
    std::vector<double> d;
    for (int i = 1; i <= 64; ++i) d.push_back(double((i * 7) % 11 - 3));
    const WilcoxonResult r = wilcoxon_signed_rank(d);
    EXPECT_EQ(r.n, 58u);
    EXPECT_EQ(r.zeros, 6u);
    EXPECT_FALSE(r.exact);
    EXPECT_DOUBLE_EQ(r.w_plus, 1425.0);
    EXPECT_NEAR(r.p / 9.88109852308355e-06, 1.0, 1e-9);
    d.insert(d.end(), {kInf, kInf, -kInf});
    const WilcoxonResult s = wilcoxon_signed_rank(d);
    EXPECT_DOUBLE_EQ(s.w_plus, 1545.0);
    EXPECT_NEAR(s.p / 1.59889586299e-05, 1.0, 1e-9);
}

// The exact/normal boundary. d50 = (1:50) * ifelse(1:50 %% 3 == 0, -1, 1):
// wilcox.test(d50, exact = TRUE): V = 867, p = 0.0261669681711965 (exact at n = 50 here);
// wilcox.test(c(d50, 51), exact = FALSE): V = 918, p = 0.0170537283610829.
TEST(StatisticsWilcoxon, ExactUpToFiftyPairsThenNormal) {
    std::vector<double> d;
    for (int i = 1; i <= 50; ++i) d.push_back(i % 3 == 0 ? -i : i);
    const WilcoxonResult r = wilcoxon_signed_rank(d);
    EXPECT_TRUE(r.exact);
    EXPECT_DOUBLE_EQ(r.w_plus, 867.0);
    EXPECT_NEAR(r.p, 0.0261669681711965, 1e-12);
    d.push_back(51);
    const WilcoxonResult s = wilcoxon_signed_rank(d);
    EXPECT_FALSE(s.exact);
    EXPECT_DOUBLE_EQ(s.w_plus, 918.0);
    EXPECT_NEAR(s.p, 0.0170537283610829, 1e-12);
}

TEST(StatisticsWilcoxon, AllTiedAndBadInput) {
    const WilcoxonResult r = wilcoxon_signed_rank({0, 0, 0});
    EXPECT_EQ(r.n, 0u);
    EXPECT_EQ(r.zeros, 3u);
    EXPECT_EQ(r.p, 1.0);
    EXPECT_THROW(wilcoxon_signed_rank({1, std::nan("")}), std::invalid_argument);
    EXPECT_THROW(wilcoxon_signed_rank(std::vector<double>{1}, std::vector<double>{1, 2}),
                 std::invalid_argument);
}

// R: p.adjust(c(0.01, 0.04, 0.03, 0.005), "holm") = 0.03 0.06 0.06 0.02 (the step-down
// maximum makes 0.04's 0.04 into 0.06); p.adjust(c(0.02, 0.5, 0.001, 0.04, 0.03, 0.2, 0.01),
// "holm") = 0.100 0.500 0.007 0.120 0.120 0.400 0.060; NA stays NA and is not counted.
TEST(StatisticsHolm, MatchesRsPAdjust) {
    const auto a = holm_adjust({0.01, 0.04, 0.03, 0.005});
    const std::vector<double> ra = {0.03, 0.06, 0.06, 0.02};
    ASSERT_EQ(a.size(), ra.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], ra[i], 1e-12) << i;
    const auto b = holm_adjust({0.02, 0.5, 0.001, 0.04, 0.03, 0.2, 0.01});
    const std::vector<double> rb = {0.100, 0.500, 0.007, 0.120, 0.120, 0.400, 0.060};
    for (std::size_t i = 0; i < b.size(); ++i) EXPECT_NEAR(b[i], rb[i], 1e-12) << i;
    const auto c = holm_adjust({0.01, std::nan(""), 0.04, 0.03, 0.005});
    EXPECT_NEAR(c[0], 0.03, 1e-12);
    EXPECT_TRUE(std::isnan(c[1]));
    EXPECT_NEAR(c[2], 0.06, 1e-12);
    EXPECT_NEAR(c[4], 0.02, 1e-12);
    // Capped at 1.
    const auto d = holm_adjust({0.6, 0.7});
    EXPECT_EQ(d[0], 1.0);
    EXPECT_EQ(d[1], 1.0);
    EXPECT_TRUE(holm_adjust({}).empty());
}

TEST(StatisticsA12, KnownValuesAndMagnitudes) {
    EXPECT_DOUBLE_EQ(a12({1, 2, 3}, {1, 2, 3}), 0.5);
    EXPECT_DOUBLE_EQ(a12({4, 5, 6}, {1, 2, 3}), 1.0);
    EXPECT_DOUBLE_EQ(a12({1, 2, 3}, {4, 5, 6}), 0.0);
    // By hand: of the 6 pairs (x, y) of {1, 2, 3} x {2, 4}, one has x > y (3 > 2) and one a tie
    // (2 = 2): (1 + 0.5) / 6.
    EXPECT_DOUBLE_EQ(a12({1, 2, 3}, {2, 4}), 0.25);
    EXPECT_DOUBLE_EQ(a12_lower_is_better({1, 2, 3}, {2, 4}), 0.75);
    // Failed runs: +inf is worse than every solved run and ties with +inf. {10, inf} against
    // {12, inf}, lower is better: 10 beats both (2), inf ties inf (0.5): 2.5 / 4.
    EXPECT_DOUBLE_EQ(a12_lower_is_better({10, kInf}, {12, kInf}), 0.625);
    EXPECT_TRUE(std::isnan(a12({}, {1})));
    EXPECT_EQ(a12_magnitude(0.5), Magnitude::Negligible);
    EXPECT_EQ(a12_magnitude(0.5599), Magnitude::Negligible);
    EXPECT_EQ(a12_magnitude(0.56), Magnitude::Small);
    EXPECT_EQ(a12_magnitude(0.64), Magnitude::Medium);
    EXPECT_EQ(a12_magnitude(0.71), Magnitude::Large);
    EXPECT_EQ(a12_magnitude(0.2), Magnitude::Large);  // symmetric: 1 - 0.2 = 0.8
    EXPECT_EQ(a12_magnitude(0.38), Magnitude::Small);
    EXPECT_STREQ(to_string(Magnitude::Medium), "medium");
}

}  // namespace
}  // namespace saco::experiment::stats
