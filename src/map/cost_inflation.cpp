#include "saco/map/cost_inflation.hpp"

#include <cmath>
#include <string>

#include "saco/core/error.hpp"
#include "saco/map/distance_field.hpp"

namespace saco {

void check_cost_inflation(const CostInflation& p) {
    std::string bad;
    const auto need = [&bad](bool ok, const std::string& what) {
        if (!ok) bad += (bad.empty() ? "" : "; ") + what;
    };
    need(std::isfinite(p.inflation_radius) && p.inflation_radius >= 0.0,
         "inflation_radius must be finite and >= 0");
    need(std::isfinite(p.cost_scaling_factor) && p.cost_scaling_factor >= 0.0,
         "cost_scaling_factor must be finite and >= 0");
    need(std::isfinite(p.inscribed_radius) && p.inscribed_radius >= 0.0,
         "the inscribed (robot) radius must be finite and >= 0");
    need(std::isfinite(p.resolution) && p.resolution > 0.0, "resolution must be finite and > 0");
    if (!bad.empty()) throw ConfigError("cost inflation: " + bad);
}

std::uint8_t inflation_cost(double distance_cells, const CostInflation& p) {
    if (distance_cells == 0.0) return kLethalCost;
    const double d = distance_cells * p.resolution;
    if (d <= p.inscribed_radius) return kInscribedCost;
    const double factor = std::exp(-p.cost_scaling_factor * (d - p.inscribed_radius));
    // Nav2 truncates to its unsigned char; factor <= 1 keeps the value within 0..252.
    return static_cast<std::uint8_t>(static_cast<double>(kMaxTraversableCost) * factor);
}

std::int64_t inflation_cells(const CostInflation& p) {
    if (p.inflation_radius <= 0.0) return 0;
    return static_cast<std::int64_t>(std::ceil(p.inflation_radius / p.resolution));
}

CostLayer inflate_costs(const Grid& grid, const std::vector<std::uint8_t>& unknown,
                        const CostInflation& params, const StopCondition* stop) {
    check_cost_inflation(params);
    const bool has_unknown = !unknown.empty();
    if (has_unknown && static_cast<std::int64_t>(unknown.size()) != grid.size())
        throw ConfigError("cost inflation: the unknown mask does not match the map's size");
    const auto is_unknown = [&](std::size_t i) { return has_unknown && unknown[i] != 0; };
    const std::size_t n = static_cast<std::size_t>(grid.size());
    // Only lethal cells inflate: unknown cells are not sources of the distance field.
    Grid lethal(grid.width(), grid.height());
    for (std::size_t i = 0; i < n; ++i)
        if (grid.data()[i] != 0 && !is_unknown(i))
            lethal.set_blocked(grid.cell(static_cast<CellIndex>(i)));
    const DistanceField field(lethal, stop);
    CostLayer costs(grid.width(), grid.height());
    const long long reach = inflation_cells(params);
    // Compared as exact integers: a distance within the radius is sq <= reach^2.
    const long long reach_sq = reach > 3037000499LL ? -1 : reach * reach;
    for (std::size_t i = 0; i < n; ++i) {
        const Cell c = grid.cell(static_cast<CellIndex>(i));
        if (is_unknown(i)) {
            costs.set(c, kUnknownCost);
            continue;
        }
        const long long sq = field.squared_at(c);
        if (sq < 0) continue;  // no lethal cell at all (or the field was cut short)
        if (sq == 0) {
            costs.set(c, kLethalCost);
        } else if (reach_sq < 0 || sq <= reach_sq) {
            costs.set(c, inflation_cost(std::sqrt(static_cast<double>(sq)), params));
        }
    }
    return costs;
}

}  // namespace saco
