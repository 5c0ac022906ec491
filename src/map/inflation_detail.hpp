#pragma once
// inflate()'s two exact methods, each usable alone so that tests can hold one against the other.

#include "saco/core/grid.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/map/inflation.hpp"

namespace saco::detail {

/// The largest margin (cells) inflate() grows by row dilation; above it, by the distance
/// transform, whose cost does not grow with the margin.
inline constexpr double kRowDilationMaxMargin = 64.0;

/// inflate() by a separable exact distance transform: O(cells) whatever the margin.
Grid inflate_by_transform(const Grid& grid, double margin_cells, InflationRule rule,
                          const StopCondition* stop);

/// inflate() by dilating bit-packed rows with the rule's structuring element (OR of shifted
/// rows): O(cells * margin / 64). margin_cells at most kRowDilationMaxMargin.
Grid inflate_by_rows(const Grid& grid, double margin_cells, InflationRule rule,
                     const StopCondition* stop);

}  // namespace saco::detail
