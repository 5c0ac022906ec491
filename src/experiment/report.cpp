#include "saco/experiment/report.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "saco/core/error.hpp"
#include "saco/io/atomic_file.hpp"
#include "saco/io/plot.hpp"
#include "saco/metrics/path_metrics.hpp"
#include "saco/planners/stop_condition.hpp"

namespace saco::experiment {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string join(const std::string& dir, const std::string& name) {
    return (fs::path(dir) / name).string();
}

std::string fmt2(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

/// Writes a picture in every format the request asks for; appends the file names.
template <typename PngFn, typename SvgFn>
void both(const Request& req, const std::string& base, PngFn png, SvgFn svg,
          std::vector<std::string>& files) {
    if (req.outputs.png) {
        png(base + ".png");
        files.push_back(base + ".png");
    }
    if (req.outputs.svg) {
        svg(base + ".svg");
        files.push_back(base + ".svg");
    }
}

/// Median over seeds of the best-so-far path length at each iteration (1-based).
Series convergence_series(const Request& req, const std::vector<RunRecord>& records,
                          std::size_t planner, std::size_t map, std::size_t problem) {
    std::vector<std::vector<double>> per_run;
    std::size_t longest = 0;
    for (const auto& r : records) {
        if (r.spec.planner != planner || r.spec.map != map || r.spec.problem != problem) continue;
        std::vector<double> curve;
        double best = kNaN;
        for (const auto& t : r.report.result.trace) {
            if (t.best_length && (std::isnan(best) || *t.best_length < best)) best = *t.best_length;
            curve.push_back(best);
        }
        longest = std::max(longest, curve.size());
        per_run.push_back(std::move(curve));
    }
    Series s;
    s.label = req.planners[planner].label;
    for (std::size_t k = 0; k < longest; ++k) {
        std::vector<double> values;
        for (const auto& c : per_run) {
            if (c.empty()) continue;
            // A run that stopped early (stagnation) keeps its final best.
            const double v = k < c.size() ? c[k] : c.back();
            if (std::isfinite(v)) values.push_back(v);
        }
        s.x.push_back(double(k + 1));
        s.y.push_back(values.empty() ? kNaN : make_stat(values).median);
    }
    return s;
}

}  // namespace

std::string file_stem(const std::string& label) {
    std::string out;
    for (char c : label) {
        const bool ok =
            std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
        out += ok ? c : '_';
    }
    return out.empty() ? std::string("_") : out;
}

std::vector<std::string> write_pictures(const Request& req, const std::vector<RunRecord>& records,
                                        const Summary& summary, const std::string& dir) {
    (void)summary;
    std::vector<std::string> files;
    if (!req.outputs.png && !req.outputs.svg) return files;
    const std::size_t np = req.planners.size();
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
            pic.start = prob.start;
            pic.goal = prob.goal;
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
                    layer.label = req.planners[p].label + ": no path";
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

            // Convergence: median best-so-far length per iteration (Figs. 7, 9, 11).
            LineChart chart;
            chart.title = req.name + ": convergence on " + map.label +
                          (map.problems.size() == 1 ? "" : " " + prob.id) + " (median of " +
                          std::to_string(req.seeds.size()) + " seeds)";
            chart.x_label = "iteration";
            chart.y_label = "best path length so far (cells)";
            for (std::size_t p = 0; p < np; ++p) {
                if (!req.planners[p].colony) continue;
                Series s = convergence_series(req, records, p, m, q);
                s.colour = palette_colour(p);
                chart.series.push_back(std::move(s));
            }
            if (!chart.series.empty()) {
                both(
                    req, join(dir, "convergence_" + stem),
                    [&](const std::string& f) { write_line_chart_png(chart, f); },
                    [&](const std::string& f) { write_line_chart_svg(chart, f); }, files);
            }

            // Pheromone fields of the colony planners' pictured runs.
            if (req.outputs.heat_map) {
                for (std::size_t p = 0; p < np; ++p) {
                    if (!req.planners[p].colony || reps[p] == SIZE_MAX) continue;
                    std::vector<double> field;
                    run_one(req, records[reps[p]].spec, &field);
                    HeatMap hm;
                    hm.grid = &map.map->grid;
                    hm.values = std::move(field);
                    hm.title = req.planners[p].label + " pheromone after seed " +
                               std::to_string(records[reps[p]].spec.seed) + " on " + map.label;
                    hm.value_label = "pheromone (sum over outgoing edges, log scale)";
                    hm.log_scale = true;
                    both(
                        req,
                        join(dir, "pheromone_" + stem + "_" + file_stem(req.planners[p].label)),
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
        runtime_box.y_label = "runtime (ms)";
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
    std::error_code ec;
    fs::create_directories(options.out_dir, ec);
    if (ec || !fs::is_directory(options.out_dir)) {
        throw IoError("cannot create the output folder '" + options.out_dir +
                      "': " + (ec ? ec.message() : std::string("not a folder")));
    }
    const std::vector<RunSpec> runs = expand_runs(request);
    result.threads = effective_threads(request, runs.size(), options.threads);
    const nlohmann::json header = header_json(request, runs.size(), result.threads, utc_now());
    const std::string header_file = join(options.out_dir, "header.json");
    write_text_file(header_file, [&](std::ostream& o) { o << header.dump(1) << "\n"; });
    result.files.push_back(header_file);

    // runs.jsonl: streamed (one flushed line per completed run) to a .part file, renamed into
    // place once every run is in. An interrupted experiment leaves the .part with whole lines.
    const std::string runs_file = join(options.out_dir, "runs.jsonl");
    const std::string part_file = runs_file + ".part";
    std::ofstream part(part_file, std::ios::binary | std::ios::trunc);
    if (!part) {
        throw IoError("cannot write '" + part_file + "': " + std::strerror(errno));
    }
    part << header.dump() << "\n";
    part.flush();
    RunnerOptions ro;
    ro.threads = options.threads;
    ro.cancel = options.cancel;
    ro.on_progress = options.on_progress;
    bool write_failed = false;
    ro.on_run = [&](const RunRecord& rec) {
        part << run_json(request, rec).dump() << "\n";
        part.flush();
        write_failed = write_failed || !part;
    };
    const double t0 = steady_seconds();
    result.records = run_experiment(request, runs, ro);
    result.wall_seconds = steady_seconds() - t0;
    part.close();
    if (write_failed || !part) throw IoError("cannot write '" + part_file + "': write failed");
    if (result.records.size() == runs.size()) {
        if (std::rename(part_file.c_str(), runs_file.c_str()) != 0) {
            throw IoError("cannot write '" + runs_file + "': " + std::strerror(errno));
        }
        result.files.push_back(runs_file);
    } else {
        result.files.push_back(part_file);
    }

    result.summary = summarise(request, result.records);
    nlohmann::json sj = summary_json(request, result.summary);
    sj["header"] = header;
    sj["wall_seconds"] = result.wall_seconds;
    sj["completed_runs"] = result.records.size();
    const std::string sfile = join(options.out_dir, "summary.json");
    write_text_file(sfile, [&](std::ostream& o) { o << sj.dump(1) << "\n"; });
    const std::string mdfile = join(options.out_dir, "summary.md");
    write_text_file(mdfile,
                    [&](std::ostream& o) { write_summary_markdown(request, result.summary, o); });
    const std::string csvfile = join(options.out_dir, "summary.csv");
    write_text_file(csvfile,
                    [&](std::ostream& o) { write_summary_csv(request, result.summary, o); });
    result.files.insert(result.files.end(), {sfile, mdfile, csvfile});

    if (request.outputs.ompl) {
        const std::string odir = join(options.out_dir, "ompl");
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
                write_text_file(f, [&](std::ostream& o) {
                    write_ompl_log(request, result.records, m, q, header, result.wall_seconds, o);
                });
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

}  // namespace saco::experiment
