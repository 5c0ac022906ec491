#include "saco/map/distance_field.hpp"

#include <cmath>

namespace saco {
namespace {

constexpr double kInf = 1e30;

// 1-D squared distance transform of f (Felzenszwalb & Huttenlocher 2012): the lower envelope of
// parabolas rooted at the finite samples. Handles all-infinite input (returns infinities).
void transform_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                  std::vector<double>& z) {
    const int n = static_cast<int>(f.size());
    const auto intersect = [&f](int q, int p) {
        return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
               (2.0 * (q - p));
    };
    int k = -1;
    for (int q = 0; q < n; ++q) {
        if (f[q] >= kInf) continue;  // only obstacle-rooted parabolas take part
        if (k < 0) {
            k = 0;
            v[0] = q;
            z[0] = -kInf;
            z[1] = kInf;
            continue;
        }
        double s = intersect(q, v[k]);
        while (s <= z[k]) {  // terminates at k = 0 because z[0] = -inf
            --k;
            s = intersect(q, v[k]);
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kInf;
    }
    if (k < 0) {
        for (int q = 0; q < n; ++q) d[q] = kInf;
        return;
    }
    int j = 0;
    for (int q = 0; q < n; ++q) {
        while (z[j + 1] < q) ++j;
        const double dq = q - v[j];
        d[q] = dq * dq + f[v[j]];
    }
}

}  // namespace

DistanceField::DistanceField(const Grid& grid) : width_(grid.width()), height_(grid.height()) {
    const int w = width_;
    const int h = height_;
    has_obstacles_ = grid.blocked_count() > 0;
    sq_.assign(static_cast<std::size_t>(grid.size()), -1);
    if (!has_obstacles_) return;
    const int n = std::max(w, h);
    std::vector<double> f(n), d(n), z(n + 1);
    std::vector<int> v(n);
    std::vector<double> col(static_cast<std::size_t>(grid.size()));
    // Columns first, then rows.
    f.resize(h);
    d.resize(h);
    for (int x = 0; x < w; ++x) {
        for (int y = 0; y < h; ++y) f[y] = grid.is_blocked({x, y}) ? 0.0 : kInf;
        transform_1d(f, d, v, z);
        for (int y = 0; y < h; ++y) col[static_cast<std::size_t>(y) * w + x] = d[y];
    }
    f.resize(w);
    d.resize(w);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) f[x] = col[static_cast<std::size_t>(y) * w + x];
        transform_1d(f, d, v, z);
        for (int x = 0; x < w; ++x) {
            sq_[static_cast<std::size_t>(y) * w + x] = static_cast<long long>(d[x]);
        }
    }
}

long long DistanceField::squared_at(Cell c) const {
    if (c.x < 0 || c.y < 0 || c.x >= width_ || c.y >= height_) return -1;
    return sq_[static_cast<std::size_t>(c.y) * width_ + c.x];
}

std::optional<double> DistanceField::at(Cell c) const {
    const long long s = squared_at(c);
    if (s < 0) return std::nullopt;
    return std::sqrt(static_cast<double>(s));
}

}  // namespace saco
