#include "saco/statistics/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace saco::experiment::stats {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// The median of two middle order statistics a <= b, as quantile_type7 computes it for finite
/// values; (x, +inf) gives +inf and (+inf, +inf) stays +inf instead of inf - inf = NaN.
double middle(double a, double b) {
    if (a == b) return a;
    if (std::isinf(a) || std::isinf(b)) return a + b;  // +-inf, or NaN for (-inf, +inf)
    return a + 0.5 * (b - a);
}

void reject_nan(const std::vector<double>& v, const char* what) {
    for (double x : v) {
        if (std::isnan(x)) throw std::invalid_argument(std::string(what) + ": NaN value");
    }
}

}  // namespace

Interval wilson_interval(std::size_t successes, std::size_t trials, double z) {
    if (successes > trials) throw std::invalid_argument("wilson_interval: successes > trials");
    if (trials == 0) return {0.0, 1.0};
    const double n = static_cast<double>(trials);
    const double p = static_cast<double>(successes) / n;
    const double z2 = z * z;
    const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    const double half = z / (1.0 + z2 / n) * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
    // At k = 0 and k = n the bound is 0 or 1 analytically; rounding must not move it off.
    const double low = successes == 0 ? 0.0 : std::max(0.0, centre - half);
    const double high = successes == trials ? 1.0 : std::min(1.0, centre + half);
    return {low, high};
}

double median(std::vector<double> values) {
    reject_nan(values, "median");
    if (values.empty()) return kNaN;
    const std::size_t n = values.size();
    const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(values.begin(), mid, values.end());
    const double upper = *mid;
    if (n % 2 == 1) return upper;
    const double lower = *std::max_element(values.begin(), mid);
    return middle(lower, upper);
}

std::uint64_t uniform_below(std::mt19937_64& rng, std::uint64_t n) {
    if (n == 0) throw std::invalid_argument("uniform_below: n = 0");
    __extension__ using U128 = unsigned __int128;
    U128 m = static_cast<U128>(rng()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
        // Reject the (2^64 mod n) low words that would make some results one draw likelier.
        const std::uint64_t threshold = (0 - n) % n;
        while (low < threshold) {
            m = static_cast<U128>(rng()) * n;
            low = static_cast<std::uint64_t>(m);
        }
    }
    return static_cast<std::uint64_t>(m >> 64);
}

Interval bootstrap_median_interval(const std::vector<double>& values, std::size_t resamples,
                                   std::uint64_t seed) {
    if (resamples == 0) throw std::invalid_argument("bootstrap_median_interval: resamples = 0");
    reject_nan(values, "bootstrap_median_interval");
    if (values.empty()) return {kNaN, kNaN};
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t n = sorted.size();
    // A resample's median depends only on how often each sorted position was drawn: count the
    // draws, then walk the counts to the middle order statistics (O(n) per resample, no sort).
    std::vector<std::size_t> count(n);
    std::vector<double> medians(resamples);
    std::mt19937_64 rng(seed);
    const std::size_t lo_rank = (n - 1) / 2, hi_rank = n / 2;  // 0-based middle positions
    for (std::size_t b = 0; b < resamples; ++b) {
        std::fill(count.begin(), count.end(), 0);
        for (std::size_t i = 0; i < n; ++i) ++count[uniform_below(rng, n)];
        std::size_t seen = 0, j = 0;
        while (seen + count[j] <= lo_rank) seen += count[j++];
        const double lower = sorted[j];
        while (seen + count[j] <= hi_rank) seen += count[j++];
        medians[b] = middle(lower, sorted[j]);
    }
    std::sort(medians.begin(), medians.end());
    const std::size_t k = (resamples + 39) / 40;  // ceil(resamples * 0.025), at least 1
    return {medians[k - 1], medians[resamples - k]};
}

WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& differences) {
    reject_nan(differences, "wilcoxon_signed_rank");
    WilcoxonResult res;
    std::vector<double> d;
    d.reserve(differences.size());
    for (double x : differences) {
        if (x == 0.0) {
            ++res.zeros;
        } else {
            d.push_back(x);
        }
    }
    const std::size_t n = d.size();
    res.n = n;
    res.exact = n <= kWilcoxonExactMax;
    if (n == 0) return res;
    // Ranks of |d|, doubled so that midranks are integers: a tie group at sorted positions
    // i..j (1-based) has midrank (i + j) / 2, doubled i + j. Infinite magnitudes compare equal,
    // so they form one tie group above every finite one.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return std::fabs(d[a]) < std::fabs(d[b]); });
    std::vector<std::uint64_t> rank2(n);
    double tie_term = 0.0;  // sum of t^3 - t over tie groups
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i;
        while (j + 1 < n && std::fabs(d[order[j + 1]]) == std::fabs(d[order[i]])) ++j;
        for (std::size_t k = i; k <= j; ++k) rank2[order[k]] = (i + 1) + (j + 1);
        const double t = static_cast<double>(j - i + 1);
        tie_term += t * t * t - t;
        i = j + 1;
    }
    std::uint64_t s_obs = 0;  // 2 W+
    for (std::size_t i = 0; i < n; ++i) {
        if (d[i] > 0) s_obs += rank2[i];
    }
    res.w_plus = static_cast<double>(s_obs) / 2.0;
    const double nd = static_cast<double>(n);
    if (res.exact) {
        // Under H0 each sign is + or - with probability 1/2, independently: the number of the
        // 2^n sign patterns whose positive doubled ranks sum to s, by the subset-sum recursion.
        // Counts reach at most 2^50, exact in 64-bit integers and in doubles.
        const std::uint64_t total2 = static_cast<std::uint64_t>(n) * (n + 1);  // sum of rank2
        std::vector<std::uint64_t> ways(total2 + 1, 0);
        ways[0] = 1;
        std::uint64_t reach = 0;
        for (std::uint64_t r : rank2) {
            reach += r;
            for (std::uint64_t s = reach; s >= r; --s) ways[s] += ways[s - r];
        }
        // Two-sided as R: the tail on the observed side, doubled, capped at 1. The null
        // distribution is symmetric about total2 / 2, so the two tails are mirror images.
        std::uint64_t tail = 0;
        if (2 * s_obs > total2) {
            for (std::uint64_t s = s_obs; s <= total2; ++s) tail += ways[s];
        } else {
            for (std::uint64_t s = 0; s <= s_obs; ++s) tail += ways[s];
        }
        res.p = std::min(1.0, 2.0 * std::ldexp(static_cast<double>(tail), -static_cast<int>(n)));
        return res;
    }
    const double z0 = res.w_plus - nd * (nd + 1.0) / 4.0;
    const double sigma = std::sqrt(nd * (nd + 1.0) * (2.0 * nd + 1.0) / 24.0 - tie_term / 48.0);
    const double correction = z0 > 0 ? 0.5 : (z0 < 0 ? -0.5 : 0.0);
    const double z = (z0 - correction) / sigma;
    // 2 min(Phi(z), 1 - Phi(z)) = erfc(|z| / sqrt 2), without the cancellation of 1 - Phi.
    res.p = std::min(1.0, std::erfc(std::fabs(z) / std::sqrt(2.0)));
    return res;
}

WilcoxonResult wilcoxon_signed_rank(const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() != y.size()) {
        throw std::invalid_argument("wilcoxon_signed_rank: samples of different sizes");
    }
    reject_nan(x, "wilcoxon_signed_rank");
    reject_nan(y, "wilcoxon_signed_rank");
    std::vector<double> d(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) d[i] = x[i] == y[i] ? 0.0 : x[i] - y[i];
    return wilcoxon_signed_rank(d);
}

std::vector<double> holm_adjust(const std::vector<double>& p) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!std::isnan(p[i])) order.push_back(i);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
    std::vector<double> adj(p.size(), kNaN);
    const std::size_t m = order.size();
    double running = 0.0;  // the step-down maximum keeps the adjusted values monotone
    for (std::size_t i = 0; i < m; ++i) {
        running = std::max(running, std::min(1.0, static_cast<double>(m - i) * p[order[i]]));
        adj[order[i]] = running;
    }
    return adj;
}

double a12(const std::vector<double>& x, const std::vector<double>& y) {
    reject_nan(x, "a12");
    reject_nan(y, "a12");
    if (x.empty() || y.empty()) return kNaN;
    std::vector<double> ys = y;
    std::sort(ys.begin(), ys.end());
    // Twice the Mann-Whitney U of x: 2 per y below, 1 per y equal; integers, so exact.
    std::uint64_t twice_u = 0;
    for (double v : x) {
        const auto [lo, hi] = std::equal_range(ys.begin(), ys.end(), v);
        twice_u +=
            2 * static_cast<std::uint64_t>(lo - ys.begin()) + static_cast<std::uint64_t>(hi - lo);
    }
    return static_cast<double>(twice_u) /
           (2.0 * static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

double a12_lower_is_better(const std::vector<double>& x, const std::vector<double>& y) {
    return a12(y, x);
}

Magnitude a12_magnitude(double a) {
    const double e = std::max(a, 1.0 - a);
    if (e >= 0.71) return Magnitude::Large;
    if (e >= 0.64) return Magnitude::Medium;
    if (e >= 0.56) return Magnitude::Small;
    return Magnitude::Negligible;
}

const char* to_string(Magnitude m) {
    switch (m) {
        case Magnitude::Negligible:
            return "negligible";
        case Magnitude::Small:
            return "small";
        case Magnitude::Medium:
            return "medium";
        case Magnitude::Large:
            return "large";
    }
    return "?";
}

}  // namespace saco::experiment::stats
