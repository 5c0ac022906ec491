#include "saco/experiment/report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <string_view>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "saco/core/error.hpp"
#include "saco/core/format.hpp"
#include "saco/core/motion.hpp"
#include "saco/core/stop_condition.hpp"
#include "saco/experiment/run_log.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/json.hpp"
#include "saco/io/map_io.hpp"
#include "saco/io/plot.hpp"
#include "saco/metrics/path_metrics.hpp"

namespace saco::experiment {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kMaxRunLogBytes = std::int64_t{1} << 36;
constexpr std::int64_t kMaxRequestBytes = 16 << 20;
/// A runs log's header line: the request's echo and a few fields.
constexpr std::int64_t kMaxHeaderLineBytes = 2 * kMaxRequestBytes;

/// A header record (header.json or a log's first line). Not JSON at all is null, which the
/// callers report as "no header"; a JSON too deep or too large is refused with its line.
nlohmann::json read_header_json(std::string_view text, const std::string& file) {
    try {
        return parse_json(text, printable_path(file));
    } catch (const JsonParseError& e) {
        if (e.problem().rfind("invalid JSON", 0) == 0) return nullptr;
        throw;
    }
}

/// A file of lines, each handed to write(2) whole as soon as it is given (no user-space
/// buffer), so the kernel has every completed line and a kill can cut at most the last one.
/// A bench folder's files are never written through links, nor into a FIFO or device put in
/// their place: IoError naming the file (a new name is fine).
void check_bench_file(const std::string& file) {
    struct stat st {};
    if (::lstat(file.c_str(), &st) != 0) return;
    if (S_ISLNK(st.st_mode)) {
        throw IoError("cannot write '" + file +
                      "': it is a symbolic link (a bench folder's files are never written "
                      "through links; remove it)");
    }
    if (!S_ISREG(st.st_mode)) {
        throw IoError("cannot write '" + file +
                      "': it is not a regular file (a bench folder's files are regular files; "
                      "remove it)");
    }
}

/// A folder saco creates in a bench folder (ompl/): not a link either.
void check_bench_subfolder(const std::string& folder) {
    struct stat st {};
    if (::lstat(folder.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
        throw IoError("cannot write into '" + folder +
                      "': it is a symbolic link (a bench folder's files are never written "
                      "through links; remove it)");
    }
}

class LineFile {
  public:
    LineFile(std::string path, bool append) : path_(std::move(path)) {
        // Always O_APPEND: each line lands at the end of the file, never over another. Never
        // through a link (O_NOFOLLOW), nor into anything but a regular file.
        check_bench_file(path_);
        fd_ = ::open(path_.c_str(),
                     O_WRONLY | O_CREAT | O_CLOEXEC | O_APPEND | O_NOFOLLOW | O_NONBLOCK |
                         (append ? 0 : O_TRUNC),
                     0666);
        if (fd_ < 0) throw IoError("cannot write '" + path_ + "': " + std::strerror(errno));
        struct stat st {};
        if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
            ::close(fd_);
            fd_ = -1;
            check_bench_file(path_);
            throw IoError("cannot write '" + path_ + "': it is not a regular file");
        }
        ::fcntl(fd_, F_SETFL, O_APPEND);  // blocking writes again
    }
    ~LineFile() {
        if (fd_ >= 0) ::close(fd_);
    }
    LineFile(const LineFile&) = delete;
    LineFile& operator=(const LineFile&) = delete;

    void write_line(std::string line) {
        line += '\n';
        write_text(line);
    }
    void write_text(std::string_view text) {
        while (!text.empty()) {
            const ssize_t n = ::write(fd_, text.data(), text.size());
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) fail(n < 0 ? errno : EIO);
            text.remove_prefix(static_cast<std::size_t>(n));
        }
    }
    /// Syncs and closes, so the lines are on disk before the file is renamed.
    void close() {
        if (fd_ < 0) return;
        const int fd = fd_;
        fd_ = -1;
        if (::fsync(fd) != 0) {
            const int err = errno;
            ::close(fd);
            fail(err);
        }
        if (::close(fd) != 0) fail(errno);
    }

  private:
    [[noreturn]] void fail(int err) const {
        throw IoError("cannot write '" + path_ + "': " + std::strerror(err));
    }
    std::string path_;
    int fd_ = -1;
};

std::string join(const std::string& dir, const std::string& name) {
    return (fs::path(dir) / name).string();
}

std::string fmt2(double v) {
    char buf[64];
    saco::format_c(buf, sizeof buf, "%.2f", v);
    return buf;
}

/// Writes a picture in every format the request asks for; appends the file names.
template <typename PngFn, typename SvgFn>
void both(const Request& req, const std::string& base, PngFn png, SvgFn svg,
          std::vector<std::string>& files) {
    // The plot writers follow links as every output does: the name is checked here first.
    if (req.outputs.png) {
        check_bench_file(base + ".png");
        png(base + ".png");
        files.push_back(base + ".png");
    }
    if (req.outputs.svg) {
        check_bench_file(base + ".svg");
        svg(base + ".svg");
        files.push_back(base + ".svg");
    }
}

}  // namespace

std::string file_stem(const std::string& label) {
    std::string out;
    bool replaced = false;  // the last character of out stands for unsafe ones
    for (char c : label) {
        const bool ok =
            std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
        if (ok) {
            out += c;
            replaced = false;
        } else if (!replaced) {
            // A run of unsafe characters is one '_': "SACO (paper)" is SACO_paper, not
            // SACO__paper_.
            out += '_';
            replaced = true;
        }
    }
    if (replaced && out.size() > 1) out.pop_back();
    return out.empty() ? std::string("_") : out;
}

namespace {

/// Cells reachable from `start` under `motion` (1 = yes, row-major), for the pheromone picture.
std::vector<std::uint8_t> reachable_from(const Grid& grid, const MotionModel& motion, Cell start) {
    const auto w = static_cast<std::size_t>(grid.width());
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(grid.size()), 0);
    if (!grid.is_free(start)) return seen;
    std::vector<Cell> stack{start};
    seen[static_cast<std::size_t>(start.y) * w + static_cast<std::size_t>(start.x)] = 1;
    while (!stack.empty()) {
        const Cell c = stack.back();
        stack.pop_back();
        for (int dir = 0; dir < 8; ++dir) {
            if (!motion.can_step(grid, c, dir)) continue;
            const Cell n = step(c, dir);
            auto& s = seen[static_cast<std::size_t>(n.y) * w + static_cast<std::size_t>(n.x)];
            if (s != 0) continue;
            s = 1;
            stack.push_back(n);
        }
    }
    return seen;
}

}  // namespace

namespace {

/// Smac 2D's cost_travel_multiplier in its code (Node2D's default) and as its README suggests
/// for a trade-off between path length and distance from obstacles.
constexpr double kSmacDefaultMultiplier = 1.0;
constexpr double kSmacReadmeMultiplier = 2.0;
/// Nav2's InflationLayer defaults in its code (nav2_costmap_2d) and in nav2_bringup's parameters.
constexpr double kNav2CodeInflationRadius = 0.55;
constexpr double kNav2CodeScalingFactor = 10.0;
constexpr double kBringupInflationRadius = 0.70;
constexpr double kBringupScalingFactor = 3.0;
constexpr double kBringupRobotRadius = 0.22;

std::string gnum(double v) {
    char buf[64];
    saco::format_c(buf, sizeof buf, "%g", v);
    return buf;
}

/// The cost layer settings every map shares, for the trade-off figure's subtitle.
std::string cost_settings(const Request& req) {
    std::optional<CostInflation> shared;
    bool same = true, costmap = false;
    for (const MapSpec& m : req.maps) {
        if (!m.map->cost_inflation) {
            costmap = costmap || !m.map->costs.empty();
            same = false;
            continue;
        }
        const CostInflation& c = *m.map->cost_inflation;
        if (!shared) {
            shared = c;
        } else if (shared->inflation_radius != c.inflation_radius ||
                   shared->cost_scaling_factor != c.cost_scaling_factor ||
                   shared->inscribed_radius != c.inscribed_radius) {
            same = false;
        }
    }
    if (!shared || !same) return costmap ? "cost images and inflation layers per map" : "";
    const CostInflation& c = *shared;
    std::string text = "Nav2 InflationLayer: inflation_radius " + gnum(c.inflation_radius) +
                       ", cost_scaling_factor " + gnum(c.cost_scaling_factor) + ", robot_radius " +
                       gnum(c.inscribed_radius);
    if (c.inflation_radius == kBringupInflationRadius &&
        c.cost_scaling_factor == kBringupScalingFactor &&
        c.inscribed_radius == kBringupRobotRadius) {
        text += " (nav2_bringup's; Nav2's code: " + gnum(kNav2CodeInflationRadius) + ", " +
                gnum(kNav2CodeScalingFactor) + ")";
    } else if (c.inflation_radius == kNav2CodeInflationRadius &&
               c.cost_scaling_factor == kNav2CodeScalingFactor) {
        text += " (Nav2's code defaults)";
    }
    return text;
}

}  // namespace

ParetoChart trade_off_chart(const Request& req, const Summary& summary, bool mean_clearance) {
    ParetoChart chart;
    const bool units = !summary.trade_offs.empty() && summary.trade_offs.front().map_units;
    const std::string unit = units ? "map units" : "cells";
    chart.title = req.name + ": safety against length across W";
    chart.subtitle = cost_settings(req);
    chart.x_label = "mean path length (" + unit + ", raw grid path)";
    chart.y_label = std::string(mean_clearance ? "mean clearance" : "mean minimum clearance") +
                    " (" + unit + ")";
    chart.anchors = {"Smac 2D's default W = " + gnum(kSmacDefaultMultiplier) + " (its code)",
                     "Smac 2D README's trade-off W = " + gnum(kSmacReadmeMultiplier)};
    for (std::size_t i = 0; i < summary.trade_offs.size(); ++i) {
        const TradeOff& t = summary.trade_offs[i];
        ParetoFront front;
        std::size_t refused = 0;
        double refused_from = std::numeric_limits<double>::infinity();
        for (const TradeOffPoint& p : t.points) {
            if (p.errors > 0) {
                ++refused;
                refused_from = std::min(refused_from, p.cost_travel_multiplier);
                continue;
            }
            ParetoPoint point;
            point.x = p.length;
            point.y = mean_clearance ? p.mean_clearance : p.min_clearance;
            point.label = "W=" + gnum(p.cost_travel_multiplier);
            if (p.cost_travel_multiplier == kSmacDefaultMultiplier) point.anchor = 0;
            if (p.cost_travel_multiplier == kSmacReadmeMultiplier) point.anchor = 1;
            front.points.push_back(std::move(point));
        }
        front.label = t.entry + " (" + std::to_string(t.paired) + " runs)";
        if (refused > 0) {
            front.label += refused == t.points.size() ? ": refused"
                                                      : ": W >= " + gnum(refused_from) + " refused";
        }
        front.colour = palette_colour(i);
        chart.fronts.push_back(std::move(front));
    }
    chart.note =
        "each point: one W's means over the runs every W of the planner solved; better: up "
        "and to the left";
    return chart;
}

std::vector<std::string> write_pictures(const Request& req, const std::vector<RunRecord>& records,
                                        const Summary& summary, const std::string& dir) {
    std::vector<std::string> files;
    if (!req.outputs.png && !req.outputs.svg) return files;
    // The safety/length trade-off over every map, when the request weighs costs.
    if (!summary.trade_offs.empty()) {
        for (const bool mean : {true, false}) {
            const ParetoChart chart = trade_off_chart(req, summary, mean);
            both(
                req, join(dir, mean ? "pareto_mean_clearance" : "pareto_min_clearance"),
                [&](const std::string& f) { write_pareto_chart_png(chart, f, 960, 680); },
                [&](const std::string& f) { write_pareto_chart_svg(chart, f, 960, 680); }, files);
        }
    }
    const std::size_t np = req.planners.size();
    // Each planner's part of a file name; two labels with the same stem ("A*" and "A") are told
    // apart by the later one's index.
    std::vector<std::string> planner_stem;
    for (std::size_t p = 0; p < np; ++p) {
        std::string stem = file_stem(req.planners[p].label);
        if (std::find(planner_stem.begin(), planner_stem.end(), stem) != planner_stem.end()) {
            stem += "_" + std::to_string(p + 1);
        }
        planner_stem.push_back(std::move(stem));
    }
    for (std::size_t m = 0; m < req.maps.size(); ++m) {
        const MapSpec& map = req.maps[m];
        const std::string mstem = file_stem(map.label);
        const std::size_t shown =
            std::min<std::size_t>(map.problems.size(), std::size_t(req.outputs.max_path_pictures));
        for (std::size_t q = 0; q < shown; ++q) {
            const ProblemSpec& prob = map.problems[q];
            const std::string stem =
                mstem + (map.problems.size() == 1 ? "" : "_" + file_stem(prob.id));
            // Paths of every planner over the map (Figs. 6, 8, 10, 12).
            MapPicture pic;
            pic.grid = &map.map->grid;
            pic.original = &map.map->original;
            if (!map.map->costs.empty()) pic.costs = &map.map->costs;
            pic.start = prob.start;
            pic.goal = prob.goal;
            pic.max_px = 1600;  // as saco plan's default --picture-size
            if (map.map->frame_given) pic.frame = map.map->frame;
            if (!map.map->unknown.empty()) pic.unknown = &map.map->unknown;
            pic.title = req.name + ": " + map.label +
                        (map.problems.size() == 1 ? "" : " " + prob.id) + " (" +
                        req.outputs.picture_run + " run of " + std::to_string(req.seeds.size()) +
                        " per planner)";
            std::vector<std::size_t> reps(np, SIZE_MAX);
            for (std::size_t p = 0; p < np; ++p) {
                const auto idx = representative_run(req, records, p, m, q);
                PathLayer layer;
                layer.colour = palette_colour(p);
                // Exact planners dashed, so a colony path under them shows through where they
                // overlap; beyond 8 layers the palette repeats, dashed tells them apart.
                layer.dashed = !req.planners[p].stochastic || p >= 8;
                if (!idx) {
                    const GroupSummary* g = summary.find(p, m);
                    layer.label =
                        req.planners[p].label +
                        (g && g->errors == g->runs && g->runs > 0 ? ": refused" : ": no path");
                    pic.paths.push_back(std::move(layer));
                    continue;
                }
                reps[p] = *idx;
                const RunRecord& r = records[*idx];
                layer.label = req.planners[p].label + ": " + fmt2(r.report.metrics->length) + ", " +
                              std::to_string(r.report.metrics->inflection_points) +
                              " turns (seed " + std::to_string(r.spec.seed) + ")";
                layer.points = to_points(r.report.result.path);
                layer.markers = r.report.result.path.size() <= 120 && np <= 4;
                pic.paths.push_back(std::move(layer));
            }
            both(
                req, join(dir, "paths_" + stem),
                [&](const std::string& f) { write_map_png(pic, f); },
                [&](const std::string& f) { write_map_svg(pic, f); }, files);

            // Convergence: median best-so-far length per iteration (Figs. 7, 9, 11), every seed
            // counted (no path yet = +inf, a gap), and under it the seeds solved by then.
            LineChart chart;
            chart.x_label = "iteration";
            chart.y_label = "best path length so far (cells)";
            LinePanel solved_panel;
            solved_panel.y_label = "seeds solved";
            std::size_t runs = 0;
            std::size_t fewest = SIZE_MAX, most = 0;  // seeds solved by the last iteration
            for (std::size_t p = 0; p < np; ++p) {
                if (!req.planners[p].iterative) continue;
                const Convergence c = convergence(records, p, m, q);
                const std::size_t last = c.solved.empty() ? 0 : c.solved.back();
                runs = std::max(runs, c.runs);
                fewest = std::min(fewest, last);
                most = std::max(most, last);
                Series s, n;
                s.label = req.planners[p].label + ": " + std::to_string(last) + " of " +
                          std::to_string(c.runs) + " solved";
                n.label = req.planners[p].label + " seeds solved";
                for (std::size_t k = 0; k < c.iteration.size(); ++k) {
                    s.x.push_back(static_cast<double>(c.iteration[k]));
                    s.y.push_back(c.median_best_length[k]);
                    n.x.push_back(static_cast<double>(c.iteration[k]));
                    n.y.push_back(static_cast<double>(c.solved[k]));
                }
                s.colour = n.colour = palette_colour(p);
                chart.series.push_back(std::move(s));
                solved_panel.series.push_back(std::move(n));
            }
            solved_panel.y_max = static_cast<double>(runs);
            chart.lower = std::move(solved_panel);
            // "7 solved", or with planners that differ "4-20 solved" (each in the legend).
            const std::string solved = most == fewest
                                           ? std::to_string(most)
                                           : std::to_string(fewest) + "–" + std::to_string(most);
            chart.title = req.name + ": convergence on " + map.label +
                          (map.problems.size() == 1 ? "" : " " + prob.id) + " (median of " +
                          std::to_string(runs) + " seeds, " + solved + " solved)";
            if (!chart.series.empty()) {
                both(
                    req, join(dir, "convergence_" + stem),
                    [&](const std::string& f) { write_line_chart_png(chart, f, 900, 640); },
                    [&](const std::string& f) { write_line_chart_svg(chart, f, 900, 640); }, files);
            }

            // Pheromone fields of the colony planners' pictured runs.
            if (req.outputs.heat_map) {
                for (std::size_t p = 0; p < np; ++p) {
                    if (!req.planners[p].pheromone || reps[p] == SIZE_MAX) continue;
                    std::vector<double> field;
                    run_one(req, records[reps[p]].spec, &field);
                    // No ant reaches a blocked cell or one cut off from the start: those have
                    // no pheromone to show (grey, "unreachable"), not a pheromone of zero. A cell
                    // without an edge of the colony (pruned, outside the corridor) is 0, grey on
                    // the log scale too.
                    const std::vector<std::uint8_t> reach =
                        reachable_from(map.map->grid, req.motion, prob.start);
                    for (std::size_t i = 0; i < field.size() && i < reach.size(); ++i) {
                        if (reach[i] == 0 && map.map->grid.data()[i] == 0) field[i] = std::nan("");
                    }
                    HeatMap hm;
                    hm.grid = &map.map->grid;
                    hm.values = std::move(field);
                    hm.start = prob.start;
                    hm.goal = prob.goal;
                    hm.no_value_label = "unreachable";
                    hm.title = req.planners[p].label + " pheromone after seed " +
                               std::to_string(records[reps[p]].spec.seed) + " on " + map.label;
                    hm.value_label = "pheromone (largest on a cell's outgoing edges, log scale)";
                    hm.log_scale = true;
                    both(
                        req, join(dir, "pheromone_" + stem + "_" + planner_stem[p]),
                        [&](const std::string& f) { write_heat_map_png(hm, f); },
                        [&](const std::string& f) { write_heat_map_svg(hm, f); }, files);
                }
            }
        }

        // Box plots of length and runtime per planner, over all problems and seeds of the map.
        // With several problems, lengths are relative to the shortest found on each problem.
        std::map<std::size_t, double> shortest;
        for (const auto& r : records) {
            if (r.spec.map != m || !r.report.result.solved() || !r.report.metrics) continue;
            auto [it, fresh] = shortest.emplace(r.spec.problem, r.report.metrics->length);
            if (!fresh) it->second = std::min(it->second, r.report.metrics->length);
        }
        const bool relative = map.problems.size() > 1;
        BoxPlot length_box, runtime_box;
        length_box.title =
            req.name + ": path length on " + map.label + " (" + std::to_string(req.seeds.size()) +
            " seeds" +
            (relative ? ", " + std::to_string(map.problems.size()) + " problems" : std::string()) +
            ")";
        length_box.y_label = relative ? "length / shortest found on the problem"
                                      : "path length (cells, raw grid path)";
        runtime_box.title = req.name + ": runtime on " + map.label;
        runtime_box.y_label = "runtime (ms, log scale)";
        runtime_box.log_y = true;  // planners differ by orders of magnitude
        for (std::size_t p = 0; p < np; ++p) {
            BoxGroup lg{req.planners[p].label, {}}, rg{req.planners[p].label, {}};
            for (const auto& r : records) {
                if (r.spec.planner != p || r.spec.map != m) continue;
                rg.values.push_back(r.report.result.stats.runtime_ms);
                if (!r.report.result.solved() || !r.report.metrics) continue;
                const double len = r.report.metrics->length;
                lg.values.push_back(relative ? len / shortest[r.spec.problem] : len);
            }
            length_box.groups.push_back(std::move(lg));
            runtime_box.groups.push_back(std::move(rg));
        }
        const int width = std::max(900, 110 * static_cast<int>(np) + 200);
        both(
            req, join(dir, "box_length_" + mstem),
            [&](const std::string& f) { write_box_plot_png(length_box, f, width); },
            [&](const std::string& f) { write_box_plot_svg(length_box, f, width); }, files);
        both(
            req, join(dir, "box_runtime_" + mstem),
            [&](const std::string& f) { write_box_plot_png(runtime_box, f, width); },
            [&](const std::string& f) { write_box_plot_svg(runtime_box, f, width); }, files);
    }
    return files;
}

BenchResult run_bench(const Request& request, const BenchOptions& options) {
    BenchResult result;
    const std::string& dir = options.out_dir;
    const std::string runs_file = join(dir, "runs.jsonl");
    const std::string part_file = runs_file + ".part";
    const std::vector<RunSpec> runs = expand_runs(request);
    result.planned_runs = runs.size();
    result.threads = effective_threads(request, runs.size(), options.threads);
    // Before anything is read or run: a link planted among the files the bench writes.
    for (const char* name : {"header.json", "request.json", "runs.jsonl", "runs.jsonl.part",
                             "summary.json", "summary.md", "summary.csv"}) {
        check_bench_file(join(dir, name));
    }
    if (request.outputs.ompl) check_bench_subfolder(join(dir, "ompl"));

    // Completed runs by canonical index; a resumed bench fills some from the folder's log.
    std::vector<std::optional<RunRecord>> done(runs.size());
    nlohmann::json header;
    RunLog log;
    std::string log_file;  // the log a resumed bench read
    std::string log_text;
    std::vector<std::size_t> duplicates;  // positions in log.runs of runs listed before
    if (options.resume) {
        if (!fs::is_directory(dir)) {
            throw ConfigError("cannot resume '" + dir + "': no such folder");
        }
        log_file = fs::exists(part_file) ? part_file : runs_file;
        const std::string header_file = join(dir, "header.json");
        if (!fs::exists(log_file)) {
            if (!fs::exists(header_file)) {
                throw ConfigError("'" + dir +
                                  "' holds no bench to resume (no runs.jsonl.part or runs.jsonl)");
            }
            // Stopped before its runs log was created: nothing ran, start it afresh.
            check_run_log_header(
                request, runs.size(),
                read_header_json(read_file_limited(header_file, kMaxRequestBytes), header_file),
                header_file);
        } else {
            log_text = read_file_limited(log_file, kMaxRunLogBytes);
            log = parse_run_log(log_text, printable_path(log_file));
        }
        if (!log.header.is_null()) {
            check_run_log_header(request, runs.size(), log.header, log_file);
            header = log.header;
            const RunKeyIndex index(request, runs);
            for (std::size_t k = 0; k < log.runs.size(); ++k) {
                const auto where = [&](const std::string& what) {
                    return ParseError(log_file, log.run_lines[k], what);
                };
                const nlohmann::json& line = log.runs[k];
                const auto i = index.find(line.value("key", nlohmann::json()));
                if (!i)
                    throw where("names no run of the request: " +
                                line.value("key", nlohmann::json()).dump());
                if (done[*i]) {
                    // Only two writers on one log (saco before the folder lock) list a run twice:
                    // the first line is kept, the others dropped when the log is cut back.
                    duplicates.push_back(k);
                    continue;
                }
                try {
                    done[*i] = run_from_json(request, runs[*i], line);
                } catch (const ConfigError& e) {
                    throw where(e.what());
                }
                ++result.resumed_runs;
            }
            const nlohmann::json now = header_json(request, runs.size(), result.threads, utc_now());
            if (now.value("saco_version", nlohmann::json()) !=
                    header.value("saco_version", nlohmann::json()) ||
                now.value("git_commit", nlohmann::json()) !=
                    header.value("git_commit", nlohmann::json())) {
                result.warning = "the bench in '" + dir + "' was started by another saco build (" +
                                 header.value("saco_version", nlohmann::json()).dump() +
                                 ", commit " + header.value("git_commit", nlohmann::json()).dump() +
                                 "): the runs left may not match the completed ones";
            }
        }
        // A log cut off before its header line holds no run: start it again.
    } else {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec || !fs::is_directory(dir)) {
            throw IoError("cannot create the output folder '" + dir +
                          "': " + (ec ? ec.message() : std::string("not a folder")));
        }
        if (fs::exists(part_file)) {
            throw ConfigError("'" + dir +
                              "' holds an interrupted bench (runs.jsonl.part): continue it with "
                              "'saco bench --resume " +
                              dir + "', or remove the folder to start again");
        }
    }
    const bool fresh_log = header.is_null();
    if (fresh_log) {
        header = header_json(request, runs.size(), result.threads, utc_now());
        const std::string header_file = join(dir, "header.json");
        write_text_file(
            header_file, [&](std::ostream& o) { o << dump_json(header, 1) << "\n"; },
            OutputLinks::Refuse);
        result.files.push_back(header_file);
        // The request as written, read back by `saco bench --resume DIR`.
        const std::string request_copy = join(dir, "request.json");
        write_text_file(
            request_copy,
            [&](std::ostream& o) {
                if (request.text.empty()) {
                    o << dump_json(request.echo, 1) << "\n";
                } else {
                    o << request.text;
                }
            },
            OutputLinks::Refuse);
        result.files.push_back(request_copy);
    }

    std::vector<RunSpec> pending;
    for (const RunSpec& r : runs) {
        if (!done[r.index]) pending.push_back(r);
    }
    if (options.resume && options.on_resume) {
        ResumeFound found;
        found.log_file = log_text.empty() ? std::string() : log_file;
        found.planned = runs.size();
        found.completed = result.resumed_runs;
        found.pending = pending.size();
        found.cut_bytes = log.dropped_partial_line ? log_text.size() - log.complete_bytes : 0;
        found.duplicates = duplicates.size();
        options.on_resume(found);
    }
    // runs.jsonl.part: the header record and the completed runs, one whole line each, written
    // as each run completes, so at any moment the file holds every completed run (a kill can
    // only cut the line being written, which a resume drops). A resumed log is first cut back to
    // its complete lines, by a rewrite renamed into place.
    std::optional<LineFile> part;
    if (fresh_log) {
        part.emplace(part_file, false);
        part->write_line(dump_json(header));
    } else if (!pending.empty() || log_file == part_file || log.dropped_partial_line ||
               !duplicates.empty()) {
        if (log_file != part_file || log.dropped_partial_line || !duplicates.empty()) {
            AtomicOutput out(part_file, OutputLinks::Refuse);
            out.write(kept_run_log_text(log_text, log, duplicates));
            out.commit();  // synced before the rename
        }
        part.emplace(part_file, true);
    }
    RunnerOptions ro;
    ro.threads = options.threads;
    ro.cancel = options.cancel;
    const std::size_t resumed = result.resumed_runs;
    if (options.on_progress) {
        ro.on_progress = [&](std::size_t d, std::size_t) {
            options.on_progress(resumed + d, runs.size());
        };
    }
    ro.on_run = [&](const RunRecord& rec) {
        const nlohmann::json line = run_json(request, rec);
        part->write_line(dump_json(line));
        // Summaries are computed from the runs as the log has them, so a resumed bench,
        // which reads them back, summarises exactly the same values.
        done[rec.spec.index] = run_from_json(request, rec.spec, line);
    };
    const double t0 = steady_seconds();
    if (!pending.empty()) run_experiment(request, pending, ro);
    result.wall_seconds = steady_seconds() - t0;
    for (auto& d : done) {
        if (d) result.records.push_back(std::move(*d));
    }
    if (part) part->close();
    if (result.complete()) {
        if (part) move_file_into_place(part_file, runs_file, OutputLinks::Refuse);
        result.files.push_back(runs_file);
    } else {
        result.files.push_back(part_file);
    }

    result.summary = summarise(request, result.records);
    nlohmann::json sj = summary_json(request, result.summary);
    sj["header"] = header;
    sj["wall_seconds"] = result.wall_seconds;
    sj["resumed_runs"] = result.resumed_runs;
    const std::string sfile = join(options.out_dir, "summary.json");
    write_text_file(
        sfile, [&](std::ostream& o) { o << dump_json(sj, 1) << "\n"; }, OutputLinks::Refuse);
    const std::string mdfile = join(options.out_dir, "summary.md");
    write_text_file(
        mdfile, [&](std::ostream& o) { write_summary_markdown(request, result.summary, o); },
        OutputLinks::Refuse);
    const std::string csvfile = join(options.out_dir, "summary.csv");
    write_text_file(
        csvfile, [&](std::ostream& o) { write_summary_csv(request, result.summary, o); },
        OutputLinks::Refuse);
    result.files.insert(result.files.end(), {sfile, mdfile, csvfile});

    // An interrupted bench stops at its summaries: the pictures and logs wait for all the runs.
    if (!result.complete()) return result;
    if (request.outputs.ompl) {
        const std::string odir = join(options.out_dir, "ompl");
        check_bench_subfolder(odir);
        std::error_code ec;
        fs::create_directories(odir, ec);
        if (ec) throw IoError("cannot create '" + odir + "': " + ec.message());
        for (std::size_t m = 0; m < request.maps.size(); ++m) {
            const MapSpec& map = request.maps[m];
            for (std::size_t q = 0; q < map.problems.size(); ++q) {
                const std::string f = join(
                    odir, file_stem(map.label) +
                              (map.problems.size() == 1 ? std::string()
                                                        : "_" + file_stem(map.problems[q].id)) +
                              ".log");
                write_text_file(
                    f,
                    [&](std::ostream& o) {
                        write_ompl_log(request, result.records, m, q, header, result.wall_seconds,
                                       o);
                    },
                    OutputLinks::Refuse);
                result.files.push_back(f);
            }
        }
    }
    if (options.pictures && request.outputs.pictures) {
        auto pics = write_pictures(request, result.records, result.summary, options.out_dir);
        result.files.insert(result.files.end(), pics.begin(), pics.end());
    }
    return result;
}

Request read_bench_request(const std::string& dir) {
    if (!fs::is_directory(dir)) throw ConfigError("cannot resume '" + dir + "': no such folder");
    const std::string copy = join(dir, "request.json");
    std::string header_source;
    for (const char* name : {"header.json", "runs.jsonl.part", "runs.jsonl"}) {
        if (fs::exists(join(dir, name))) {
            header_source = join(dir, name);
            break;
        }
    }
    if (header_source.empty()) {
        throw ConfigError("'" + dir +
                          "' holds no bench to resume (no header.json, runs.jsonl.part or "
                          "runs.jsonl)");
    }
    if (!fs::exists(copy)) {
        throw ConfigError("'" + dir +
                          "' has no copy of its request (request.json): resume it with 'saco "
                          "bench REQUEST --resume " +
                          dir + "'");
    }
    nlohmann::json header;
    if (header_source.ends_with("header.json")) {
        header =
            read_header_json(read_file_limited(header_source, kMaxRequestBytes), header_source);
    } else {
        // Only the first line is needed; the log may be large.
        const std::string head = read_file_head(header_source, kMaxHeaderLineBytes);
        header = read_header_json(std::string_view(head).substr(0, head.find('\n')), header_source);
    }
    if (!header.is_object() || !header.contains("request_file") ||
        !header["request_file"].is_string()) {
        throw ConfigError(header_source + ": no header record naming the request");
    }
    const std::string request_file = header["request_file"].get<std::string>();
    RequestFiles files;
    const nlohmann::json wd = header.value("working_dir", nlohmann::json());
    if (wd.is_string()) files.working_dir = wd.get<std::string>();
    const std::string text = read_file_limited(copy, kMaxRequestBytes);
    try {
        return parse_request(text, request_file, files);
    } catch (const Error& e) {
        throw ConfigError(copy + " (the copy of " +
                          (request_file.empty() ? std::string("the request") : request_file) +
                          "): " + e.what());
    }
}

}  // namespace saco::experiment
