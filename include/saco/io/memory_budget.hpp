#pragma once
// The whole run's working-memory limit as the map readers see it: each reader checks it as soon
// as it knows the map's size, before it allocates the grid (docs/hardening.md, "Resource limits
// and time budgets").

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

namespace saco {

/// What the readers hold per cell while reading, besides the file's bytes (the grid, 1 byte a
/// cell, is counted by every reader).
inline constexpr double kGridBytesPerCell = 1.0;
/// PGM, PNG: the unknown and scaled masks (1 byte a cell each, allocated on their first cell).
inline constexpr double kImageMaskBytesPerCell = 2.0;
/// PNG: libpng's and zlib's own state besides the rows (the inflate window, the chunk buffer).
inline constexpr double kPngDecoderBytes = 256.0 * 1024.0;

/// A working-memory limit and the estimate it is compared with. The default limits nothing.
struct MemoryBudget {
    std::int64_t max_bytes = std::numeric_limits<std::int64_t>::max();
    /// The run's peak on a width x height map of at least `free_cells` free cells (the readers
    /// pass 0: not read yet), given the reader's own peak `read_bytes` (the file held, the
    /// grid, masks, decode buffers). May throw a LimitError of its own (a planner's). Null: the
    /// run is the read alone.
    std::function<double(std::int64_t width, std::int64_t height, std::int64_t free_cells,
                         double read_bytes)>
        estimate;

    bool limited() const { return max_bytes < std::numeric_limits<std::int64_t>::max(); }
    /// The estimate for a width x height map: estimate(...), or read_bytes without one.
    double bytes(std::int64_t width, std::int64_t height, std::int64_t free_cells,
                 double read_bytes) const {
        return estimate ? estimate(width, height, free_cells, read_bytes) : read_bytes;
    }
    /// LimitError "name: a WxH map needs about X MiB of working memory ... over the limit of Y
    /// MiB" when the estimate exceeds max_bytes, or the estimate's own LimitError (a planner's
    /// memory or work bound); the estimate runs whenever there is one, limited or not.
    void check(std::int64_t width, std::int64_t height, std::int64_t free_cells, double read_bytes,
               const std::string& name) const;
    /// LimitError before a file of `file_bytes` bytes (over 1 MiB) is read whole when holding it
    /// alone exceeds max_bytes.
    void check_file(double file_bytes, const std::string& name) const;
};

}  // namespace saco
