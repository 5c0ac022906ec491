// A POST /api/plan body (plan_request_from_json, check_plan_request, run_plan_request): only saco
// errors; an accepted request has every value in its documented range, and it plans on a small
// map held in memory (its map name is not opened) within a short time budget, giving a document
// whose status is one of the three and whose path, when solved, runs from start to goal; its
// text, written from the numbers, is its tree's dump.

#include <cmath>
#include <string>

#include "fuzz_common.hpp"
#include "saco/io/json.hpp"
#include "saco/setup/plan_request.hpp"

namespace {

using namespace saco;

/// A 12 x 10 map with a wall that has a gap, prepared as load_planning_map would.
const PlanningMap& small_map() {
    static const PlanningMap map = [] {
        PlanningMap m;
        m.file = "fuzz";
        m.format = "matrix";
        m.original = Grid(12, 10);
        for (std::int32_t y = 0; y < 8; ++y) m.original.set_blocked({6, y});
        m.grid = m.original;
        return m;
    }();
    return map;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(fuzz::as_text(data, size));
    fuzz::expect_only_saco_errors([&] {
        const nlohmann::json body = parse_json(text, "plan request");
        const PlanRequest request = plan_request_from_json(body);
        const PlanSetup setup = check_plan_request(request);
        FUZZ_CHECK(setup.info != nullptr, "accepted request without a planner");
        FUZZ_CHECK(request.threads >= 1 && request.threads <= 256, "threads out of range");
        FUZZ_CHECK(request.max_turn >= 0.0 && request.max_turn <= 180.0, "max_turn out of range");
        FUZZ_CHECK(std::isfinite(request.time_budget) && request.time_budget >= 0.0,
                   "time_budget out of range");
        FUZZ_CHECK(request.max_memory > 0.0 && request.max_work > 0.0, "limits out of range");
        // The colony planners' parameters may ask for hours of work: the budget ends it.
        StopCondition stop;
        stop.set_time_budget(0.05);
        PlanSetup small = setup;
        small.limits.max_memory_bytes =
            std::min<std::int64_t>(small.limits.max_memory_bytes, std::int64_t{256} << 20);
        small.request.threads = 1;
        const auto planner = small.make_planner();
        const PlanOutcome outcome = run_plan_request(small, small_map(), *planner, &stop);
        const PlanDocument parts = plan_document_parts(outcome, small_map());
        const nlohmann::json doc = plan_document(outcome, small_map());
        FUZZ_CHECK(parts.text() == dump_json(doc) && parts.text(1) == dump_json(doc, 1),
                   "the document's text is not its dump");
        const std::string status = doc.at("status").get<std::string>();
        FUZZ_CHECK(status == "solved" || status == "no_path" || status == "not_found",
                   "unknown status");
        const PlanResult& r = outcome.report.result;
        if (r.solved()) {
            FUZZ_CHECK(
                !r.path.empty() && r.path.front() == outcome.start && r.path.back() == outcome.goal,
                "a solved path that does not join start and goal");
        }
    });
    return 0;
}
