#pragma once
// Inferential statistics for `saco bench` summaries: confidence intervals for a success rate and
// a median, the Wilcoxon signed-rank test on paired runs, Holm's correction for a family of
// tests, and the Vargha-Delaney A12 effect size. Standard library only; every result is a pure
// function of its arguments (the bootstrap draws from a fixed seed with saco's own integer
// mapping), so the same runs give the same figures on every machine and standard library.
//
// References: E. B. Wilson, JASA 22 (1927) 209-212; R. G. Newcombe, Stat. Med. 17 (1998)
// 857-872; B. Efron and R. J. Tibshirani, An Introduction to the Bootstrap (1993), ch. 13;
// F. Wilcoxon, Biometrics Bull. 1 (1945) 80-83; M. Hollander and D. A. Wolfe, Nonparametric
// Statistical Methods (1973); S. Holm, Scand. J. Statist. 6 (1979) 65-70; A. Vargha and
// H. D. Delaney, J. Educ. Behav. Stat. 25 (2000) 101-132; D. Lemire, ACM TOMACS 29 (2019) 3.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace saco::experiment::stats {

/// The standard normal quantile of 0.975: two-sided 95% intervals.
inline constexpr double kZ95 = 1.959963984540054;

/// A closed interval [low, high]; NaN bounds (the default) when there is nothing to estimate.
struct Interval {
    double low = std::numeric_limits<double>::quiet_NaN();
    double high = std::numeric_limits<double>::quiet_NaN();
};

/// Wilson score interval for a proportion of `successes` in `trials` (no continuity
/// correction; R's prop.test(correct = FALSE)). Chosen over the Wald interval p +- z sqrt(pq/n),
/// which collapses to [1, 1] at 20 of 20 and undercovers at small n (Brown, Cai and DasGupta,
/// Stat. Sci. 16 (2001) 101-133). trials = 0: [0, 1] (nothing is known). Bounds clamped to
/// [0, 1]; successes > trials is a caller error (std::invalid_argument).
Interval wilson_interval(std::size_t successes, std::size_t trials, double z = kZ95);

/// Median of `values` (the mean of the two middle order statistics when n is even; bit for bit
/// the type 7 median of saco::quantile_type7 for finite values). +inf is allowed and sorts
/// last: a middle pair (x, +inf) has median +inf. NaN when empty; NaN values are a caller error.
double median(std::vector<double> values);

/// A uniform integer in [0, n), n > 0, from one generator: Lemire's multiply-shift with his
/// rejection step, so it is unbiased and fully specified (std::uniform_int_distribution is
/// not: libstdc++, libc++ and MSVC map the same engine output to different integers).
std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n);

/// Bootstrap resamples and seed of bootstrap_median_interval's defaults. The seed is fixed so
/// that a summary is reproducible; every call starts from it, so an interval depends only on
/// its own values.
inline constexpr std::size_t kBootstrapResamples = 2000;
inline constexpr std::uint64_t kBootstrapSeed = 0x5ac0'b007;  // below 2^53: exact in any JSON

/// Percentile bootstrap 95% interval of the median (Efron and Tibshirani, ch. 13): `resamples`
/// samples of n values drawn with replacement, the median of each, and the k-th smallest and
/// k-th largest of those medians with k = ceil(resamples / 40) (the 50th and the 1951st of
/// 2000, so the interval of -x is minus the interval of x). No interpolation, so +inf values
/// (failed runs) give a +inf bound rather than NaN. `values` are sorted first: the interval
/// depends on the multiset of values, not on their order. Empty: [NaN, NaN]; resamples = 0 is
/// a caller error. Note the percentile interval of a median is coarse for small n (it can only
/// land on sample values or midpoints of two) and undercovers below about n = 10.
Interval bootstrap_median_interval(const std::vector<double>& values,
                                   std::size_t resamples = kBootstrapResamples,
                                   std::uint64_t seed = kBootstrapSeed);

/// Non-zero pairs up to which wilcoxon_signed_rank computes the exact p-value. R's wilcox.test
/// uses the exact distribution for n < 50 and only without ties or zeros; here it is exact for
/// n <= 50 with ties too.
inline constexpr std::size_t kWilcoxonExactMax = 50;

struct WilcoxonResult {
    std::size_t n = 0;      ///< non-zero differences: the pairs the test uses
    std::size_t zeros = 0;  ///< zero differences dropped
    double w_plus = 0.0;    ///< sum of the ranks of the positive differences (R's V)
    double p = 1.0;         ///< two-sided p-value; 1 when n = 0 (every pair tied)
    bool exact = true;      ///< exact null distribution (n <= kWilcoxonExactMax), else normal
};

/// Wilcoxon signed-rank test of "the differences are symmetric about 0", two-sided.
/// Zero differences are dropped (Wilcoxon's own method, as R's wilcox.test; not Pratt's, which
/// ranks them and drops their ranks). Tied magnitudes get midranks. n <= kWilcoxonExactMax:
/// the exact p-value, the null distribution of 2 W+ enumerated by dynamic programming over the
/// doubled ranks (integers even with midranks, so ties are handled exactly, unlike the
/// textbook tables), p = min(1, 2 P(W+ <= w)) or the upper tail, whichever is smaller, as R.
/// Larger n: the normal approximation with R's tie correction (sum (t^3 - t) / 48 off the
/// variance) and continuity correction (0.5 towards the mean). Differences may be +-inf (a run
/// of one side failed): they are larger in magnitude than every finite difference and tie
/// among themselves. NaN is a caller error (std::invalid_argument).
WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& differences);

/// The same on the paired samples x[i], y[i] (equal lengths): differences x - y, where two
/// equal infinities (both runs failed) are a zero difference, a tie.
WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y);

/// Holm's step-down adjustment, as R's p.adjust(p, "holm"): with the m p-values sorted
/// ascending, p_(i) becomes max over j <= i of min(1, (m - j + 1) p_(j)), returned in the
/// input order. It controls the family-wise error rate without the independence that Hochberg
/// or Hommel need, and rejects everything Bonferroni rejects. NaN entries stay NaN and are not
/// counted in m (R's n = sum(!is.na(p))).
std::vector<double> holm_adjust(const std::vector<double>& p);

/// Vargha-Delaney A12: the probability that a value drawn from x is larger than one drawn from
/// y, ties counting 1/2 (the Mann-Whitney U / (n m)). 0.5 = no tendency; +inf compares as
/// larger than every finite value and equal to +inf. NaN when either sample is empty.
double a12(const std::vector<double>& x, const std::vector<double>& y);

/// A12 where lower is better (lengths, turns, runtimes): the probability that x is better
/// (smaller) than y, ties 1/2; a12(y, x).
double a12_lower_is_better(const std::vector<double>& x, const std::vector<double>& y);

/// Vargha and Delaney's magnitude labels, symmetric about 0.5: by max(A, 1 - A), at least
/// 0.71 large, 0.64 medium, 0.56 small, below that negligible.
enum class Magnitude { Negligible, Small, Medium, Large };
Magnitude a12_magnitude(double a12);
const char* to_string(Magnitude m);  ///< "negligible", "small", "medium", "large"

}  // namespace saco::experiment::stats
