#pragma once
// Time budgets while a map is read: the parsers poll the run's StopCondition as they go, so a
// budget that ends in the middle of reading a large map ends the read too.

#include <cstdint>
#include <exception>
#include <vector>

#include "saco/core/grid.hpp"

#include "saco/core/stop_condition.hpp"

namespace saco {

/// Thrown by a map parser whose `stop` fired mid-read. read_map and load_planning_map turn it
/// into an incomplete map (LoadedMap::complete false): callers that pass MapReadOptions::stop
/// never see it.
class ReadStopped : public std::exception {
  public:
    /// The map's size when its header had given it, else 0 x 0.
    ReadStopped(std::int64_t width, std::int64_t height) : width_(width), height_(height) {}
    const char* what() const noexcept override {
        return "the time budget ended while the map was read";
    }
    std::int64_t width() const { return width_; }
    std::int64_t height() const { return height_; }

  private:
    std::int64_t width_;
    std::int64_t height_;
};

/// Polls `stop` (null: never fires) once per WorkPoll::kEvery cells read; throws ReadStopped
/// with the size known so far when it has fired.
class ReadPoll {
  public:
    explicit ReadPoll(const StopCondition* stop) : poll_(stop) {}
    void size(std::int64_t width, std::int64_t height) {
        width_ = width;
        height_ = height;
    }
    void operator()(std::int64_t cells) {
        if (poll_(cells)) throw ReadStopped(width_, height_);
    }
    /// A free width x height grid, its memory first touched a chunk at a time between polls
    /// (16 MB of page faults on a 4096 x 4096 map take tens of ms).
    Grid grid(std::int64_t width, std::int64_t height) {
        return Grid(static_cast<std::int32_t>(width), static_cast<std::int32_t>(height),
                    cells(width, height));
    }
    /// grid()'s storage before it is a grid: width x height zero bytes, touched as grid() does.
    std::vector<std::uint8_t> cells(std::int64_t width, std::int64_t height) {
        std::vector<std::uint8_t> cells;
        if (!assign_polled(cells, static_cast<std::size_t>(width * height), std::uint8_t{0}, poll_))
            throw ReadStopped(width_, height_);
        return cells;
    }

  private:
    WorkPoll poll_;
    std::int64_t width_ = 0;
    std::int64_t height_ = 0;
};

}  // namespace saco
