// saco generate random|dam: benchmark maps not built around any published path
// (saco/generate/fair_maps.hpp, docs/fair-maps.md). All logic is the library's; this writes the
// file (saco/io/atomic_file.hpp) and says what it wrote.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "saco/core/error.hpp"
#include "saco/core/real_text.hpp"
#include "saco/generate/fair_maps.hpp"
#include "saco/io/atomic_file.hpp"

namespace saco::cli {
namespace {

struct RandomArgs {
    RandomGridSpec spec;
    std::string out;
    std::string format;  // "", "matrix", "movingai"
    bool fsync = false;
};

struct DamArgs {
    DamSpec spec;
    std::string scale = "30x20";
    std::string out;
    bool fsync = false;
};

constexpr const char* kFsyncHelp =
    "wait until the file is on the disk before it replaces its target (safe from a system "
    "crash too; without it the replace is still atomic for any failure of saco)";

bool ends_with(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// "60x40" (metres) into the spec's basin size.
void parse_scale(const std::string& text, DamSpec& spec) {
    const auto x = text.find('x');
    double w = 0.0, h = 0.0;
    if (x == std::string::npos || parse_real(text.substr(0, x), w) != RealText::Ok ||
        parse_real(text.substr(x + 1), h) != RealText::Ok) {
        throw ConfigError("--scale must be WIDTHxHEIGHT in metres (e.g. 60x40), not '" + text +
                          "'");
    }
    spec.width_m = w;
    spec.height_m = h;
}

void print_written(const std::string& out, const std::string& what) {
    if (is_stdout(out)) return;  // the file is the output
    std::printf("wrote %s: %s\n", out.c_str(), what.c_str());
    flush_stdout();
}

}  // namespace

void add_generate_command(CLI::App& app, int& exit_code) {
    CLI::App* cmd = app.add_subcommand(
        "generate",
        "write a benchmark map: a random-obstacle grid or a dam-site scene (docs/fair-maps.md)");
    cmd->require_subcommand(1);

    auto r = std::make_shared<RandomArgs>();
    CLI::App* random = cmd->add_subcommand(
        "random",
        "a random-obstacle grid: exactly round(density x cells) blocked cells, the top-left "
        "start and bottom-right goal free and connected (8-connected, no corner cutting)");
    random->add_option("--width", r->spec.width, "columns")->capture_default_str();
    random->add_option("--height", r->spec.height, "rows")->capture_default_str();
    random->add_option("--density", r->spec.density, "fraction of all cells blocked, in [0, 1)")
        ->capture_default_str();
    random->add_option("--seed", r->spec.seed, "the map's seed")->capture_default_str();
    random->add_option("--out", r->out, "the file to write ('-': standard output)")->required();
    random
        ->add_option("--format", r->format,
                     "matrix (saco's 0/1 text with a '#' header naming the command and the "
                     "draw) or movingai (.map, no header); default: movingai for a .map name, "
                     "else matrix")
        ->check(CLI::IsMember({"matrix", "movingai"}));
    random->add_flag("--fsync", r->fsync, kFsyncHelp);
    random->callback([r, &exit_code] {
        set_sync_outputs(r->fsync);
        check_output(r->out);
        const GeneratedGrid g = generate_random_grid(r->spec);
        const bool movingai =
            r->format.empty() ? ends_with(r->out, ".map") : r->format == "movingai";
        write_file(r->out, movingai ? g.movingai : g.text);
        print_written(r->out, std::to_string(g.grid.width()) + "x" +
                                  std::to_string(g.grid.height()) + ", " +
                                  std::to_string(g.blocked) + " cells blocked, attempt " +
                                  std::to_string(g.attempt) + ", start " + to_string(g.start) +
                                  ", goal " + to_string(g.goal));
        exit_code = kExitFound;
    });

    auto d = std::make_shared<DamArgs>();
    CLI::App* dam = cmd->add_subcommand(
        "dam",
        "a dam-site scene (JSON, metres): a dam face with gates, piers and intake towers along "
        "the north edge, debris in the basin; start and goal connected after the margin");
    dam->add_option("--scale", d->scale, "basin WIDTHxHEIGHT in metres")->capture_default_str();
    dam->add_option("--cell-size", d->spec.cell_size, "metres per cell (margin: half a cell)")
        ->capture_default_str();
    dam->add_option("--seed", d->spec.seed, "the scene's seed")->capture_default_str();
    dam->add_option("--gates", d->spec.gates, "gates in the face (default: basin width / 15 m)");
    dam->add_option("--piers", d->spec.piers, "piers (default and at most: gates + 1)");
    dam->add_option("--intakes", d->spec.intakes, "intake towers (default: gates / 2, at least 1)");
    dam->add_option("--rocks", d->spec.rocks, "rocks (default: one per 50 square metres)");
    dam->add_option("--logs", d->spec.logs, "logs (default: one per 150 square metres)");
    dam->add_option("--out", d->out, "the scene file to write ('-': standard output)")->required();
    dam->add_flag("--fsync", d->fsync, kFsyncHelp);
    dam->callback([d, &exit_code] {
        set_sync_outputs(d->fsync);
        parse_scale(d->scale, d->spec);
        check_output(d->out);
        const GeneratedScene g = generate_dam_scene(d->spec);
        write_file(d->out, g.json);
        print_written(d->out, "attempt " + std::to_string(g.attempt) + ", start " +
                                  to_string(g.start) + ", goal " + to_string(g.goal) +
                                  " (grid cells)");
        exit_code = kExitFound;
    });
}

}  // namespace saco::cli
