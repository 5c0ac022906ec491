#include "saco/io/memory_budget.hpp"

#include <cstdio>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"

namespace saco {

namespace {
constexpr double kMiB = 1024.0 * 1024.0;

[[noreturn]] void refuse(const std::string& name, const char* what, double bytes,
                         std::int64_t max_bytes) {
    char text[256];
    saco::format_c(text, sizeof text,
                   "%s needs about %.4g MiB of working memory (reading, modelling and planning), "
                   "over the limit of %.4g MiB (raise the max_memory limit)",
                   what, bytes / kMiB, static_cast<double>(max_bytes) / kMiB);
    throw LimitError(name + ": " + text);
}
}  // namespace

void MemoryBudget::check(std::int64_t width, std::int64_t height, std::int64_t free_cells,
                         double read_bytes, const std::string& name) const {
    // The estimate also carries the planner's limits a map's size alone decides (a colony's
    // work): it runs without a memory limit too.
    if (!limited() && !estimate) return;
    double need = 0.0;
    try {
        need = bytes(width, height, free_cells, read_bytes);
    } catch (const LimitError& e) {
        throw LimitError(name + ": " + e.what());  // a planner's own estimate, by the map
    }
    if (!limited() || need <= static_cast<double>(max_bytes)) return;
    char what[64];
    saco::format_c(what, sizeof what, "a %lldx%lld map", static_cast<long long>(width),
                   static_cast<long long>(height));
    refuse(name, what, need, max_bytes);
}

void MemoryBudget::check_file(double file_bytes, const std::string& name) const {
    // A file under 1 MiB is read and counted with the map, from its header (where a planner
    // over the limit on its own says so); this is for files that alone exhaust the limit.
    if (!limited() || file_bytes <= kMiB) return;
    // The file alone: the rest of the estimate needs the map's size, from its header.
    const double need = file_bytes;
    if (need <= static_cast<double>(max_bytes)) return;
    char what[64];
    saco::format_c(what, sizeof what, "the file (%.0f bytes)", file_bytes);
    refuse(name, what, need, max_bytes);
}

}  // namespace saco
