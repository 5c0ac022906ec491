#pragma once
// The lower envelope of the parabolas (p - q)^2 + f[q] over the finite f[q] (Felzenszwalb and
// Huttenlocher's 1-D squared distance transform), shared by obstacle inflation and the clearance
// field. Private to saco_core.

#include <limits>
#include <vector>

namespace saco::detail {

class LowerEnvelope {
  public:
    static constexpr double kInf = std::numeric_limits<double>::infinity();

    /// Builds the envelope of the parabolas rooted at every q with a finite f[q]. `f` must
    /// outlive the queries.
    void build(const std::vector<double>& f) {
        const int n = static_cast<int>(f.size());
        v_.resize(static_cast<std::size_t>(n));
        z_.resize(static_cast<std::size_t>(n) + 1);
        f_ = &f;
        k_ = -1;
        for (int q = 0; q < n; ++q) {
            if (!(f[q] < kInf)) continue;
            if (k_ < 0) {
                k_ = 0;
                v_[0] = q;
                z_[0] = -kInf;
                z_[1] = kInf;
                continue;
            }
            double s = intersect(q, v_[k_]);
            while (s <= z_[k_]) s = intersect(q, v_[--k_]);  // stops at k = 0: z[0] = -inf
            ++k_;
            v_[k_] = q;
            z_[k_] = s;
            z_[k_ + 1] = kInf;
        }
    }
    /// No finite f: the envelope is +inf everywhere.
    bool empty() const { return k_ < 0; }

    /// Sequential queries at non-decreasing p.
    class Cursor {
      public:
        explicit Cursor(const LowerEnvelope& e) : e_(e) {}
        double at(double p) {
            while (j_ < e_.k_ && e_.z_[j_ + 1] < p) ++j_;
            const double d = p - e_.v_[j_];
            return d * d + (*e_.f_)[e_.v_[j_]];
        }

      private:
        const LowerEnvelope& e_;
        int j_ = 0;
    };

  private:
    double intersect(int q, int p) const {
        const auto& f = *f_;
        return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) /
               (2.0 * (q - p));
    }
    const std::vector<double>* f_ = nullptr;
    std::vector<int> v_;
    std::vector<double> z_;
    int k_ = -1;
};

}  // namespace saco::detail
