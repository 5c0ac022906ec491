// Plot helpers that need no drawing library: the palette, nice axis numbers, box statistics.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "saco/core/error.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/plot.hpp"

namespace saco {

Rgb palette_colour(std::size_t i) {
    // Okabe & Ito (2008), ordered for contrast on white; yellow last (weak on white).
    static constexpr std::array<Rgb, 8> kPalette = {{
        {0.000, 0.447, 0.698},  // blue
        {0.835, 0.369, 0.000},  // vermillion
        {0.000, 0.620, 0.451},  // bluish green
        {0.800, 0.475, 0.655},  // reddish purple
        {0.902, 0.624, 0.000},  // orange
        {0.337, 0.706, 0.914},  // sky blue
        {0.000, 0.000, 0.000},  // black
        {0.941, 0.894, 0.259},  // yellow
    }};
    return kPalette[i % kPalette.size()];
}

// --- nice numbers -------------------------------------------------------------------------------

namespace {

/// Heckbert's nice number: 1, 2, 5 or 10 times a power of ten, near x (rounded or above it).
double nice_number(double x, bool round) {
    const double exponent = std::floor(std::log10(x));
    const double fraction = x / std::pow(10.0, exponent);
    double nice = 10.0;
    if (round) {
        if (fraction < 1.5) {
            nice = 1.0;
        } else if (fraction < 3.0) {
            nice = 2.0;
        } else if (fraction < 7.0) {
            nice = 5.0;
        }
    } else {
        if (fraction <= 1.0) {
            nice = 1.0;
        } else if (fraction <= 2.0) {
            nice = 2.0;
        } else if (fraction <= 5.0) {
            nice = 5.0;
        }
    }
    return nice * std::pow(10.0, exponent);
}

}  // namespace

NiceScale nice_scale(double data_lo, double data_hi, int target_ticks) {
    NiceScale s;
    if (!std::isfinite(data_lo) || !std::isfinite(data_hi)) data_lo = 0.0, data_hi = 1.0;
    if (data_lo > data_hi) std::swap(data_lo, data_hi);
    target_ticks = std::clamp(target_ticks, 2, 50);
    if (data_hi - data_lo <= 1e-12 * std::max(1.0, std::abs(data_hi))) {
        // All equal: a window around the value (0 -> [0, 1], 5 -> [4.5, 5.5] and so on).
        const double v = data_lo;
        const double half = v == 0.0 ? 0.5 : std::abs(v) * 0.1;
        data_lo = v == 0.0 ? 0.0 : v - half;
        data_hi = v == 0.0 ? 1.0 : v + half;
    }
    const double range = nice_number(data_hi - data_lo, false);
    s.step = nice_number(range / (target_ticks - 1), true);
    s.lo = std::floor(data_lo / s.step) * s.step;
    s.hi = std::ceil(data_hi / s.step) * s.step;
    if (!(s.hi > s.lo) || !std::isfinite(s.step) || s.step <= 0.0) {
        s = NiceScale{};
    }
    const auto n = static_cast<long long>(std::llround((s.hi - s.lo) / s.step));
    for (long long i = 0; i <= n && i <= 1000; ++i) {
        double t = s.lo + static_cast<double>(i) * s.step;
        if (std::abs(t) < s.step * 1e-9) t = 0.0;
        s.ticks.push_back(t);
    }
    return s;
}

// --- box statistics -----------------------------------------------------------------------------

double quantile_type7(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) return std::nan("");
    p = std::clamp(p, 0.0, 1.0);
    const double h = static_cast<double>(sorted.size() - 1) * p;
    const auto lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

BoxStats box_stats(const std::vector<double>& values) {
    BoxStats s;
    std::vector<double> v;
    v.reserve(values.size());
    std::copy_if(values.begin(), values.end(), std::back_inserter(v),
                 [](double x) { return std::isfinite(x); });
    std::sort(v.begin(), v.end());
    s.n = v.size();
    if (v.empty()) {
        const double nan = std::nan("");
        s.min = s.q1 = s.median = s.q3 = s.max = s.mean = s.whisker_lo = s.whisker_hi = nan;
        return s;
    }
    s.min = v.front();
    s.max = v.back();
    s.q1 = quantile_type7(v, 0.25);
    s.median = quantile_type7(v, 0.5);
    s.q3 = quantile_type7(v, 0.75);
    double sum = 0.0;
    for (double x : v) sum += x;
    s.mean = sum / static_cast<double>(v.size());
    const double iqr = s.q3 - s.q1;
    const double fence_lo = s.q1 - 1.5 * iqr;
    const double fence_hi = s.q3 + 1.5 * iqr;
    s.whisker_lo = s.q1;
    s.whisker_hi = s.q3;
    for (double x : v) {
        if (x < fence_lo || x > fence_hi) {
            s.outliers.push_back(x);
        } else {
            s.whisker_lo = std::min(s.whisker_lo, x);
            s.whisker_hi = std::max(s.whisker_hi, x);
        }
    }
    return s;
}

}  // namespace saco
