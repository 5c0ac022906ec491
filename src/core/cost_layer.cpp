#include "saco/core/cost_layer.hpp"

#include <stdexcept>
#include <string>

#include "saco/core/grid.hpp"

namespace saco {

CostLayer::CostLayer(std::int32_t width, std::int32_t height, std::uint8_t fill) {
    check_grid_size(width, height, kHardMaxCells);
    width_ = width;
    height_ = height;
    costs_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), fill);
}

CostLayer::CostLayer(std::int32_t width, std::int32_t height, std::vector<std::uint8_t> costs) {
    check_grid_size(width, height, kHardMaxCells);
    if (costs.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
        throw std::invalid_argument("CostLayer: " + std::to_string(costs.size()) + " costs for a " +
                                    std::to_string(width) + "x" + std::to_string(height) + " map");
    width_ = width;
    height_ = height;
    costs_ = std::move(costs);
}

}  // namespace saco
