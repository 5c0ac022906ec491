#pragma once
// Path metrics, computed outside the planners and the same way for all of them (Eqs. 6-9).

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "saco/core/cell.hpp"
#include "saco/core/cost_layer.hpp"
#include "saco/core/problem.hpp"
#include "saco/map/distance_field.hpp"
#include "saco/map/local_clearance.hpp"

namespace saco {

struct PathMetrics {
    double length = 0.0;                  ///< Eqs. 6-7: sum of segment lengths, cells
    int inflection_points = 0;            ///< vertices where the direction changes (theta_i > 0)
    double turn_deg = 0.0;                ///< Eq. 9: sum of the turning angles theta_i, degrees
    double max_turn_deg = 0.0;            ///< largest theta_i, degrees
    std::optional<double> min_clearance;  ///< smallest distance-field value along the path
    /// Mean distance-field value over the same samples as min_clearance (every 0.1 cell along
    /// the path, the first point included): the clearance along the path per unit of length.
    std::optional<double> mean_clearance;
    /// path_cost() of a grid path on the problem's cost layer; absent without a cost layer and
    /// for smoothed polylines.
    std::optional<double> path_cost;
    /// The distance within which the path counts as near the obstacles (cells; 0: not asked).
    double near_distance = 0.0;
    /// The length of the path whose samples (those of min_clearance) lie within near_distance
    /// of an obstacle, cells: how much of the way hugs the walls. Absent without a field or a
    /// near_distance.
    std::optional<double> near_length;
};

/// Turning angles below this (degrees) are straight continuation, not an inflection point.
inline constexpr double kStraightToleranceDeg = 1e-6;

/// Eq. 8: the angle (degrees, 0..180) between segments a->b and b->c; 0 if either is empty.
double turn_angle_deg(Point a, Point b, Point c);

/// Where the metrics read the clearance from: a whole DistanceField, a LocalClearance (the
/// sampled cells only; the same values), or nothing (null).
class ClearanceSource {
  public:
    ClearanceSource() = default;
    ClearanceSource(std::nullptr_t) {}
    ClearanceSource(const DistanceField* field) : field_(field) {}
    ClearanceSource(const LocalClearance* local) : local_(local) {}

    /// A source that is given and whose map has an obstacle.
    bool has_obstacles() const {
        return field_ != nullptr ? field_->has_obstacles()
                                 : local_ != nullptr && local_->has_obstacles();
    }
    /// As DistanceField::squared_at; -1 without a source.
    long long squared_at(Cell c) const {
        return field_ != nullptr   ? field_->squared_at(c)
               : local_ != nullptr ? local_->squared_at(c)
                                   : -1;
    }

  private:
    const DistanceField* field_ = nullptr;
    const LocalClearance* local_ = nullptr;
};

/// Metrics of a polyline. Repeated points are skipped. `field` may be null (no clearance).
/// Clearance of a polyline is sampled every 0.1 cell along each segment, using the field value
/// of the cell that contains the sample.
/// `near_distance` > 0 (cells) also measures near_length: each 0.1-cell step counts when the
/// sample that ends it has a field value <= near_distance.
PathMetrics compute_metrics(std::span<const Point> points, ClearanceSource field = {},
                            double near_distance = 0.0);
PathMetrics compute_metrics(std::span<const Cell> cells, ClearanceSource field = {},
                            double near_distance = 0.0);

std::vector<Point> to_points(std::span<const Cell> cells);

/// The cost-aware objective of a grid path (Smac 2D's traversal cost): the sum over its moves
/// of the move's length (1 or sqrt 2) times cost_travel_factor(cost of the cell entered,
/// multiplier), in cells; equal to the length when multiplier is 0. Summed in path order, as a
/// search accumulates it. The cells must be in `costs`' bounds.
double path_cost(std::span<const Cell> cells, const CostLayer& costs, double multiplier);

/// Result of a grid path check: ok, or the first violation.
struct PathCheck {
    bool ok = true;
    std::string problem;
};

/// A valid grid path starts at the start, ends at the goal, visits only free cells, and makes
/// only steps that the problem's motion model allows (adjacency, connectivity, corner rule).
/// It also reports a turn above the problem's max_turn_deg.
PathCheck check_path(const Problem& problem, std::span<const Cell> path);

}  // namespace saco
