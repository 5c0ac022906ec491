#pragma once
// Private to src/experiment/summary*.cpp: what the aggregation (summary.cpp) and the output
// formats (summary_json.cpp, summary_markdown.cpp, summary_csv.cpp, summary_ompl.cpp) share.

#include <cmath>
#include <limits>
#include <string>

#include "saco/core/format.hpp"

namespace saco::experiment::summary_detail {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A number of the CSV summary and the OMPL log: 10 significant digits, empty when not finite.
inline std::string csv_number(double v) {
    if (!std::isfinite(v)) return "";
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.10g", v);
    return buf;
}

}  // namespace saco::experiment::summary_detail
