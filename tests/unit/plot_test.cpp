#include "saco/io/plot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "saco/core/error.hpp"
#include "saco/io/image.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A fresh empty folder per test, removed afterwards.
class PlotTest : public ::testing::Test {
  protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               ("saco_plot_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }

    std::string file(const std::string& name) const { return (dir_ / name).string(); }
    std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) {
            names.push_back(e.path().filename().string());
        }
        return names;
    }

    fs::path dir_;
};

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Width and height from a PNG's IHDR chunk; {0, 0} when the bytes are not a PNG.
ImageSize png_size(const std::string& path) {
    const std::string b = read_all(path);
    static const std::string kSignature = "\x89PNG\r\n\x1a\n";
    if (b.size() < 24 || b.compare(0, 8, kSignature) != 0 || b.compare(12, 4, "IHDR") != 0) {
        return {0, 0};
    }
    auto be32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
        return static_cast<int>(v);
    };
    return {be32(16), be32(20)};
}

MapPicture sample_picture(const Grid& grid) {
    MapPicture p;
    p.grid = &grid;
    p.start = Cell{0, 0};
    p.goal = Cell{grid.width() - 1, grid.height() - 1};
    p.title = "saco  seed 1  length 13.07";
    p.paths.push_back(
        {"ACO path", {{0, 0}, {1, 1}, {2, 1}, {4, 3}, {4, 4}}, std::nullopt, false, false});
    p.paths.push_back({"SACO smoothed", {{0, 0}, {4, 4}}, Rgb{0.8, 0.1, 0.1}, true, true});
    return p;
}

const Grid& small_grid() {
    static const Grid g = test::grid_from_rows({
        ".....",
        "..#..",
        "..#..",
        "..#..",
        ".....",
    });
    return g;
}

LineChart sample_chart() {
    LineChart c;
    c.title = "Fitness per iteration";
    c.x_label = "iteration";
    c.y_label = "best fitness";
    for (int s = 0; s < 3; ++s) {
        Series series;
        series.label = std::string("planner-") + static_cast<char>('a' + s);
        for (int i = 1; i <= 60; ++i) {
            series.x.push_back(i);
            series.y.push_back(30.0 + s + 10.0 * std::exp(-i / 8.0));
        }
        c.series.push_back(series);
    }
    return c;
}

// --- building blocks ----------------------------------------------------------------------------

TEST(NiceScale, PicksOneTwoFiveSteps) {
    const NiceScale a = nice_scale(0.0, 10.0, 6);
    EXPECT_DOUBLE_EQ(a.step, 2.0);
    EXPECT_DOUBLE_EQ(a.lo, 0.0);
    EXPECT_DOUBLE_EQ(a.hi, 10.0);
    EXPECT_EQ(a.ticks, (std::vector<double>{0, 2, 4, 6, 8, 10}));

    const NiceScale b = nice_scale(28.3, 44.6, 6);
    EXPECT_DOUBLE_EQ(b.step, 5.0);
    EXPECT_LE(b.lo, 28.3);
    EXPECT_GE(b.hi, 44.6);
    EXPECT_DOUBLE_EQ(b.lo, 25.0);
    EXPECT_DOUBLE_EQ(b.hi, 45.0);

    const NiceScale c = nice_scale(0.001, 0.0042, 5);
    EXPECT_NEAR(c.step, 0.001, 1e-15);
    for (double t : c.ticks) EXPECT_NEAR(t / c.step, std::round(t / c.step), 1e-9);
}

TEST(NiceScale, HandlesDegenerateRanges) {
    for (double v : {0.0, 5.0, -3.0, 1e9}) {
        const NiceScale s = nice_scale(v, v);
        EXPECT_LT(s.lo, s.hi) << v;
        EXPECT_LE(s.lo, v);
        EXPECT_GE(s.hi, v);
        EXPECT_GE(s.ticks.size(), 2u);
    }
    const NiceScale n = nice_scale(kNaN, kInf);
    EXPECT_DOUBLE_EQ(n.lo, 0.0);
    EXPECT_DOUBLE_EQ(n.hi, 1.0);
    const NiceScale r = nice_scale(10.0, 0.0);  // reversed
    EXPECT_DOUBLE_EQ(r.lo, 0.0);
    EXPECT_DOUBLE_EQ(r.hi, 10.0);
}

TEST(BoxStats, UsesType7QuartilesAndTukeyWhiskers) {
    const std::vector<double> sorted = {1, 2, 3, 4};
    EXPECT_DOUBLE_EQ(quantile_type7(sorted, 0.25), 1.75);  // R: quantile(1:4, 0.25)
    EXPECT_DOUBLE_EQ(quantile_type7(sorted, 0.5), 2.5);
    EXPECT_DOUBLE_EQ(quantile_type7(sorted, 0.75), 3.25);
    EXPECT_DOUBLE_EQ(quantile_type7(sorted, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(quantile_type7(sorted, 1.0), 4.0);
    EXPECT_TRUE(std::isnan(quantile_type7({}, 0.5)));

    // 1..9 plus an outlier at 100; NaN and Inf ignored.
    const BoxStats s = box_stats({5, 3, 9, 1, 7, 100, 2, 8, 4, 6, kNaN, kInf});
    EXPECT_EQ(s.n, 10u);
    EXPECT_DOUBLE_EQ(s.median, 5.5);
    EXPECT_DOUBLE_EQ(s.q1, 3.25);
    EXPECT_DOUBLE_EQ(s.q3, 7.75);
    EXPECT_DOUBLE_EQ(s.whisker_lo, 1.0);
    EXPECT_DOUBLE_EQ(s.whisker_hi, 9.0);
    EXPECT_EQ(s.outliers, std::vector<double>{100.0});
    EXPECT_DOUBLE_EQ(s.min, 1.0);
    EXPECT_DOUBLE_EQ(s.max, 100.0);

    const BoxStats one = box_stats({4.0});
    EXPECT_EQ(one.n, 1u);
    EXPECT_DOUBLE_EQ(one.q1, 4.0);
    EXPECT_DOUBLE_EQ(one.q3, 4.0);
    EXPECT_TRUE(one.outliers.empty());

    const BoxStats none = box_stats({kNaN});
    EXPECT_EQ(none.n, 0u);
    EXPECT_TRUE(std::isnan(none.median));
}

TEST(Palette, IsOkabeItoAndCycles) {
    EXPECT_EQ(palette_colour(0), palette_colour(8));
    for (std::size_t i = 0; i < 8; ++i) {
        for (std::size_t j = i + 1; j < 8; ++j) EXPECT_NE(palette_colour(i), palette_colour(j));
    }
}

// --- map pictures -------------------------------------------------------------------------------

TEST_F(PlotTest, MapPngHasSignatureAndPredictedSize) {
    const MapPicture p = sample_picture(small_grid());
    const std::string out = file("map.png");
    write_map_png(p, out);
    const ImageSize size = png_size(out);
    EXPECT_EQ(size, map_picture_size(p));
    EXPECT_DOUBLE_EQ(map_cell_px(p), 40.0);  // 5 cells: clamped at 40 px
    EXPECT_GE(size.width, 5 * 40);
    EXPECT_GE(size.height, 5 * 40);
    EXPECT_EQ(listing(), std::vector<std::string>{"map.png"});  // no temporary left
}

TEST_F(PlotTest, MapCellSizeIsHonouredAndAutomaticForLargeMaps) {
    MapPicture p = sample_picture(small_grid());
    p.cell_px = 12;
    p.axes = false;
    EXPECT_DOUBLE_EQ(map_cell_px(p), 12.0);
    write_map_png(p, file("m.png"));
    EXPECT_EQ(png_size(file("m.png")), map_picture_size(p));

    const Grid wide(100, 20);
    MapPicture q;
    q.grid = &wide;
    EXPECT_DOUBLE_EQ(map_cell_px(q), 8.0);  // 800 px on the long side
    const Grid big(512, 512);
    q.grid = &big;
    EXPECT_DOUBLE_EQ(map_cell_px(q), 2.0);  // clamped at 2
}

TEST_F(PlotTest, MapSvgCarriesTitleAndLegendLabels) {
    const Grid inflated = test::grid_from_rows({
        ".###.",
        ".###.",
        ".###.",
        ".....",
        ".....",
    });
    MapPicture p = sample_picture(inflated);
    p.original = &small_grid();
    const std::string out = file("map.svg");
    write_map_svg(p, out);
    const std::string svg = read_all(out);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("</svg>"), std::string::npos);
    EXPECT_NE(svg.find("<title>saco  seed 1  length 13.07</title>"), std::string::npos);
    for (const char* label : {"ACO path", "SACO smoothed", "start (0, 0)", "goal (4, 4)",
                              "obstacle", "inflation margin"}) {
        EXPECT_NE(svg.find(label), std::string::npos) << label;
    }
}

TEST_F(PlotTest, SvgEscapesMarkupInLabels) {
    MapPicture p = sample_picture(small_grid());
    p.title = "a < b & \"c\"";
    p.paths[0].label = "<script>";
    write_map_svg(p, file("x.svg"));
    const std::string svg = read_all(file("x.svg"));
    EXPECT_NE(svg.find("a &lt; b &amp; &quot;c&quot;"), std::string::npos);
    EXPECT_EQ(svg.find("<script>"), std::string::npos);
    EXPECT_NE(svg.find("&lt;script&gt;"), std::string::npos);
}

TEST_F(PlotTest, LargeMapRenders) {
    const Grid g = test::random_grid(512, 512, 0.3, 7);
    MapPicture p;
    p.grid = &g;
    p.start = Cell{0, 0};
    p.goal = Cell{511, 511};
    p.title = "512 x 512";
    std::vector<Point> diagonal;
    for (int i = 0; i < 512; ++i) diagonal.push_back({double(i), double(i)});
    p.paths.push_back({"diagonal", diagonal, std::nullopt, true, false});
    write_map_png(p, file("big.png"));
    const ImageSize size = png_size(file("big.png"));
    EXPECT_EQ(size, map_picture_size(p));
    EXPECT_GE(size.width, 1024);
    write_map_svg(p, file("big.svg"));
    EXPECT_NE(read_all(file("big.svg")).find("<svg"), std::string::npos);
}

TEST_F(PlotTest, DegenerateMapInputsDoNotThrow) {
    const Grid one(1, 1);
    MapPicture p;
    p.grid = &one;
    EXPECT_NO_THROW(write_map_png(p, file("one.png")));
    EXPECT_GT(png_size(file("one.png")).width, 0);

    MapPicture q = sample_picture(small_grid());
    q.paths.push_back({"empty", {}, std::nullopt, true, true});
    q.paths.push_back({"single", {{2, 2}}, std::nullopt, true, false});
    q.paths.push_back({"broken", {{0, 0}, {kNaN, 1}, {3, 3}, {4, kInf}}, std::nullopt, true, true});
    q.paths.push_back({"", {{0, 4}, {4, 0}}, std::nullopt, false, false});  // unlisted
    q.start = Cell{-3, 50};                                                 // off the map
    q.title.clear();
    EXPECT_NO_THROW(write_map_png(q, file("q.png")));
    EXPECT_NO_THROW(write_map_svg(q, file("q.svg")));
    for (int i = 0; i < 12; ++i) q.paths.push_back({"extra", {{0, 0}, {4, 4}}, {}, false, false});
    EXPECT_NO_THROW(write_map_png(q, file("many.png")));
}

TEST_F(PlotTest, BadMapOptionsThrowConfigErrorAndWriteNothing) {
    MapPicture p;
    EXPECT_THROW(write_map_png(p, file("a.png")), ConfigError);  // no grid
    const Grid other(3, 3);
    p = sample_picture(small_grid());
    p.original = &other;
    EXPECT_THROW(write_map_png(p, file("a.png")), ConfigError);  // size mismatch
    p = sample_picture(small_grid());
    for (double bad : {-1.0, kNaN, kInf, 1000.0}) {
        p.cell_px = bad;
        EXPECT_THROW(write_map_svg(p, file("a.svg")), ConfigError) << bad;
    }
    const Grid huge(2000, 10);
    p = MapPicture{};
    p.grid = &huge;
    p.cell_px = 40;  // 80000 px wide
    EXPECT_THROW(write_map_png(p, file("a.png")), ConfigError);
    EXPECT_TRUE(listing().empty());
}

TEST_F(PlotTest, MissingFolderThrowsIoErrorNamingThePath) {
    const std::string out = file("no/such/folder/map.png");
    const MapPicture p = sample_picture(small_grid());
    try {
        write_map_png(p, out);
        FAIL() << "expected IoError";
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
    }
    EXPECT_THROW(write_map_svg(p, file("missing/map.svg")), IoError);
    EXPECT_THROW(write_line_chart_png(sample_chart(), file("missing/c.png")), IoError);
    EXPECT_THROW(write_box_plot_svg(BoxPlot{}, file("missing/b.svg")), IoError);
    HeatMap h;
    h.grid = &small_grid();
    h.values = std::vector<double>(25, 1.0);
    h.title = "heat";
    EXPECT_THROW(write_heat_map_png(h, file("missing/h.png")), IoError);
    EXPECT_TRUE(listing().empty());
}

TEST_F(PlotTest, OverwritesAnExistingFile) {
    const std::string out = file("map.png");
    std::ofstream(out) << "old contents";
    write_map_png(sample_picture(small_grid()), out);
    EXPECT_GT(png_size(out).width, 0);
    EXPECT_EQ(listing(), std::vector<std::string>{"map.png"});
}

// --- charts -------------------------------------------------------------------------------------

TEST_F(PlotTest, LineChartPngHasRequestedSize) {
    write_line_chart_png(sample_chart(), file("c.png"));
    EXPECT_EQ(png_size(file("c.png")), (ImageSize{900, 560}));
    write_line_chart_png(sample_chart(), file("d.png"), 640, 400);
    EXPECT_EQ(png_size(file("d.png")), (ImageSize{640, 400}));
}

TEST_F(PlotTest, LineChartSvgCarriesLabels) {
    LineChart c = sample_chart();
    c.log_y = true;
    write_line_chart_svg(c, file("c.svg"));
    const std::string svg = read_all(file("c.svg"));
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    for (const char* label :
         {"Fitness per iteration", "iteration", "best fitness", "planner-a", "planner-c"}) {
        EXPECT_NE(svg.find(label), std::string::npos) << label;
    }
}

TEST_F(PlotTest, DegenerateLineChartsDoNotThrow) {
    std::vector<LineChart> charts(5);
    charts[1].series = {{"empty", {}, {}, {}}};
    charts[2].series = {{"one point", {5}, {3}, {}}, {"flat", {1, 2, 3}, {7, 7, 7}, {}}};
    charts[3].series = {{"nan and inf", {1, 2, kNaN, 4, 5}, {kInf, 3, 3, kNaN, 3.5}, {}},
                        {"mismatched", {1, 2, 3}, {1}, {}},
                        {"all nan", {kNaN}, {kNaN}, {}}};
    charts[4] = sample_chart();
    charts[4].log_y = true;
    charts[4].series.push_back({"non-positive", {1, 2, 3}, {0, -1, -5}, {}});
    for (std::size_t i = 0; i < charts.size(); ++i) {
        EXPECT_NO_THROW(write_line_chart_png(charts[i], file("c.png"))) << i;
        EXPECT_NO_THROW(write_line_chart_svg(charts[i], file("c.svg"))) << i;
        LineChart log = charts[i];
        log.log_y = true;
        EXPECT_NO_THROW(write_line_chart_png(log, file("l.png"))) << i;
    }
}

/// The stroke widths an SVG draws in each colour ("rgb(100%,0%,0%)" -> widths), from cairo's
/// style attributes.
std::map<std::string, std::vector<double>> stroke_widths(const std::string& svg) {
    std::map<std::string, std::vector<double>> out;
    for (std::size_t at = svg.find("stroke-width:"); at != std::string::npos;
         at = svg.find("stroke-width:", at + 1)) {
        const std::size_t end = svg.find('"', at);
        const std::string style = svg.substr(at, end - at);
        const std::size_t colour = style.find(";stroke:");
        if (colour == std::string::npos) continue;
        const std::size_t stop = style.find(';', colour + 8);
        out[style.substr(colour + 8, stop - colour - 8)].push_back(std::stod(style.substr(13)));
    }
    return out;
}

const std::vector<std::pair<Rgb, std::string>>& pure_colours() {
    static const std::vector<std::pair<Rgb, std::string>> c = {{{1, 0, 0}, "rgb(100%,0%,0%)"},
                                                               {{0, 1, 0}, "rgb(0%,100%,0%)"},
                                                               {{0, 0, 1}, "rgb(0%,0%,100%)"},
                                                               {{1, 0, 1}, "rgb(100%,0%,100%)"}};
    return c;
}

TEST_F(PlotTest, CoincidingPathsAreNestedSoNoneHidesAnother) {
    // Four paths along the top row; the last one then turns down alone. Each earlier path is
    // wider than every later one on the shared row by 2 px or more (1 px showing on each side);
    // the last path keeps one width throughout, the same as where it runs alone.
    const Grid g =
        test::grid_from_rows({"......", "......", "......", "......", "......", "......"});
    MapPicture p;
    p.grid = &g;
    p.cell_px = 20;
    for (std::size_t i = 0; i < 4; ++i) {
        PathLayer layer;  // no label: the legend's samples would add their own strokes
        layer.colour = pure_colours()[i].first;
        for (int x = 0; x <= 5; ++x) layer.points.push_back({double(x), 0.0});
        if (i == 3) {
            for (int y = 1; y <= 5; ++y) layer.points.push_back({5.0, double(y)});
        }
        p.paths.push_back(layer);
    }
    write_map_svg(p, file("paths.svg"));
    const auto widths = stroke_widths(read_all(file("paths.svg")));
    std::vector<double> widest;
    for (const auto& [rgb, name] : pure_colours()) {
        ASSERT_TRUE(widths.count(name)) << name;
        widest.push_back(*std::max_element(widths.at(name).begin(), widths.at(name).end()));
    }
    for (std::size_t i = 1; i < widest.size(); ++i) {
        EXPECT_GE(widest[i - 1], widest[i] + 2.0) << i;
    }
    const auto& last = widths.at(pure_colours()[3].second);
    EXPECT_EQ(*std::min_element(last.begin(), last.end()), widest[3]);
    // Apart, two paths have the same width.
    MapPicture apart = p;
    apart.paths.resize(2);
    for (auto& q : apart.paths[1].points) q.y = 3.0;
    write_map_svg(apart, file("apart.svg"));
    const auto w2 = stroke_widths(read_all(file("apart.svg")));
    EXPECT_EQ(w2.at(pure_colours()[0].second), w2.at(pure_colours()[1].second));
}

TEST_F(PlotTest, CoincidingCurvesAreNestedAndTheLowerPanelIsDrawn) {
    LineChart c;
    c.title = "convergence";
    c.x_label = "iteration";
    c.y_label = "best length";
    LinePanel lower;
    lower.y_label = "seeds solved";
    lower.y_max = 20;
    for (std::size_t i = 0; i < 3; ++i) {
        // Three curves equal from iteration 5 on.
        // No labels: the legend's samples would add their own strokes.
        Series s{"", {}, {}, pure_colours()[i].first};
        Series n{"", {}, {}, pure_colours()[i].first};
        for (int k = 1; k <= 10; ++k) {
            s.x.push_back(k);
            s.y.push_back(k < 5 ? 40.0 + double(i) - k : 30.0);
            n.x.push_back(k);
            n.y.push_back(k < 5 ? double(k + i) : 20.0);
        }
        c.series.push_back(s);
        lower.series.push_back(n);
    }
    c.lower = lower;
    write_line_chart_svg(c, file("c.svg"));
    const std::string svg = read_all(file("c.svg"));
    EXPECT_NE(svg.find("seeds solved"), std::string::npos);
    const auto widths = stroke_widths(svg);
    std::vector<double> widest;
    for (std::size_t i = 0; i < 3; ++i) {
        const auto& w = widths.at(pure_colours()[i].second);
        // Each curve in both panels, apart and (from iteration 5) together.
        EXPECT_GE(w.size(), i == 2 ? 2u : 4u) << i;
        widest.push_back(*std::max_element(w.begin(), w.end()));
    }
    EXPECT_GE(widest[0], widest[1] + 2.0);
    EXPECT_GE(widest[1], widest[2] + 2.0);
    write_line_chart_png(c, file("c.png"), 900, 640);
    EXPECT_EQ(png_size(file("c.png")), (ImageSize{900, 640}));
}

TEST_F(PlotTest, ChartSizeOutOfRangeIsAConfigError) {
    EXPECT_THROW(write_line_chart_png(sample_chart(), file("c.png"), 10, 10), ConfigError);
    EXPECT_THROW(write_box_plot_png(BoxPlot{}, file("b.png"), 900, 100000), ConfigError);
    EXPECT_TRUE(listing().empty());
}

TEST_F(PlotTest, BoxPlotWritesPngAndSvg) {
    BoxPlot b;
    b.title = "Path length over 30 runs";
    b.y_label = "length (cells)";
    b.groups = {{"aco", {30, 31, 32, 33, 40}},
                {"saco", {28, 28.5, 29}},
                {"single", {5}},
                {"empty", {}},
                {"nan", {kNaN, kInf}}};
    write_box_plot_png(b, file("b.png"), 700, 450);
    EXPECT_EQ(png_size(file("b.png")), (ImageSize{700, 450}));
    write_box_plot_svg(b, file("b.svg"));
    const std::string svg = read_all(file("b.svg"));
    for (const char* label : {"<svg", "Path length over 30 runs", "aco", "saco", "single"}) {
        EXPECT_NE(svg.find(label), std::string::npos) << label;
    }
    // Many groups with long labels (rotated) and no groups at all.
    BoxPlot many;
    for (int i = 0; i < 30; ++i)
        many.groups.push_back({"a rather long label " + std::to_string(i), {1.0 * i}});
    EXPECT_NO_THROW(write_box_plot_png(many, file("many.png")));
    EXPECT_NO_THROW(write_box_plot_png(BoxPlot{}, file("none.png")));
}

TEST_F(PlotTest, ParetoChartJoinsEachFrontAndRingsItsAnchors) {
    ParetoChart c;
    c.title = "safety against length";
    c.subtitle = "Nav2 InflationLayer: inflation_radius 0.7";
    c.x_label = "mean path length (map units)";
    c.y_label = "mean clearance (map units)";
    c.anchors = {"Smac 2D default W = 1", "Smac 2D README W = 2"};
    c.note = "better: up and to the left";
    for (std::size_t f = 0; f < 3; ++f) {
        ParetoFront front;
        front.label = "front-" + std::to_string(f);
        front.colour = pure_colours()[f].first;
        for (const double w : {0.0, 1.0, 2.0, 5.0}) {
            ParetoPoint p;
            p.x = 10.0 + w + static_cast<double>(f);
            p.y = 0.3 + 0.1 * std::log1p(w) + 0.05 * static_cast<double>(f);
            p.label = "W=" + std::to_string(static_cast<int>(w));
            p.anchor = w == 1.0 ? 0 : w == 2.0 ? 1 : -1;
            front.points.push_back(p);
        }
        c.fronts.push_back(front);
    }
    write_pareto_chart_png(c, file("p.png"));
    EXPECT_EQ(png_size(file("p.png")), (ImageSize{900, 640}));
    write_pareto_chart_svg(c, file("p.svg"), 960, 680);
    const std::string svg = read_all(file("p.svg"));
    for (const char* label : {"safety against length", "inflation_radius 0.7", "front-0", "front-2",
                              "Smac 2D default W = 1", "Smac 2D README W = 2",
                              "mean clearance (map units)", "better: up and to the left"}) {
        EXPECT_NE(svg.find(label), std::string::npos) << label;
    }
    // Each front is stroked in its colour (its curve and its legend sample), and the anchors'
    // markers in ink: two anchors per front and one legend marker per anchor.
    const auto widths = stroke_widths(svg);
    for (std::size_t f = 0; f < 3; ++f) {
        ASSERT_TRUE(widths.count(pure_colours()[f].second)) << f;
        EXPECT_EQ(widths.at(pure_colours()[f].second).size(), 2u) << f;
    }
    std::size_t markers = 0;
    for (const auto& [colour, list] : widths) {
        for (const double w : list) markers += w == 1.6;
    }
    EXPECT_EQ(markers, 3u * 2u + 2u);
    // Degenerate input draws what it can.
    ParetoChart empty;
    EXPECT_NO_THROW(write_pareto_chart_png(empty, file("empty.png")));
    ParetoChart odd = c;
    odd.fronts[0].points[1].y = kNaN;
    odd.fronts[1].points.resize(1);
    odd.fronts[2].points.clear();
    EXPECT_NO_THROW(write_pareto_chart_svg(odd, file("odd.svg")));
    EXPECT_THROW(write_pareto_chart_png(c, file("small.png"), 20, 20), ConfigError);
}

TEST_F(PlotTest, HeatMapRendersAndChecksItsInput) {
    const Grid& g = small_grid();
    HeatMap h;
    h.grid = &g;
    h.title = "pheromone";
    h.value_label = "tau";
    for (int i = 0; i < 25; ++i) h.values.push_back(0.1 * i);
    write_heat_map_png(h, file("h.png"));
    const ImageSize size = png_size(file("h.png"));
    EXPECT_GE(size.width, 5 * 40);
    EXPECT_GE(size.height, 5 * 40);
    write_heat_map_svg(h, file("h.svg"));
    const std::string svg = read_all(file("h.svg"));
    EXPECT_NE(svg.find("<title>pheromone</title>"), std::string::npos);
    EXPECT_NE(svg.find("obstacle"), std::string::npos);

    h.log_scale = true;  // value 0 has no log: drawn as "no value"
    EXPECT_NO_THROW(write_heat_map_png(h, file("log.png")));
    h.values.assign(25, 3.0);  // all equal
    EXPECT_NO_THROW(write_heat_map_png(h, file("flat.png")));
    h.values.assign(25, kNaN);  // nothing to colour
    EXPECT_NO_THROW(write_heat_map_png(h, file("nan.png")));

    h.values.resize(24);
    EXPECT_THROW(write_heat_map_png(h, file("bad.png")), ConfigError);
    h.grid = nullptr;
    EXPECT_THROW(write_heat_map_png(h, file("bad.png")), ConfigError);
    EXPECT_FALSE(fs::exists(file("bad.png")));
}

TEST_F(PlotTest, LargeHeatMapRenders) {
    const Grid g = test::random_grid(512, 512, 0.2, 3);
    HeatMap h;
    h.grid = &g;
    for (int y = 0; y < 512; ++y) {
        for (int x = 0; x < 512; ++x) h.values.push_back(std::sin(x * 0.05) * std::cos(y * 0.03));
    }
    write_heat_map_png(h, file("h.png"));
    EXPECT_GE(png_size(file("h.png")).width, 1024);
}

// --- maps of the real world ---------------------------------------------------------------------

/// The numbers after `prefix` up to the end of its line of the SVG's <desc> ("x ticks: -3 -2").
std::vector<double> desc_numbers(const std::string& svg, const std::string& prefix) {
    std::vector<double> out;
    const auto at = svg.find(prefix);
    if (at == std::string::npos) return out;
    const auto end = svg.find_first_of("\n<", at);
    std::istringstream in(svg.substr(at + prefix.size(), end - at - prefix.size()));
    double v = 0.0;
    while (in >> v) out.push_back(v);
    return out;
}

TEST_F(PlotTest, MapAxesAreInMapUnitsWithAFrame) {
    const Grid g(20, 10);
    MapPicture p;
    p.grid = &g;
    MapFrame frame;
    frame.resolution = 0.5;
    frame.origin_x = -3.0;
    frame.origin_y = 2.0;
    p.frame = frame;
    write_map_svg(p, file("world.svg"));
    const std::string svg = read_all(file("world.svg"));
    EXPECT_NE(svg.find("x (map frame, map units)"), std::string::npos);
    EXPECT_NE(svg.find("y (map units)"), std::string::npos);
    // x spans -3..7 east, y 2..7 up: the labels are world coordinates, not cells.
    const std::vector<double> xs = desc_numbers(svg, "x ticks:");
    const std::vector<double> ys = desc_numbers(svg, "y ticks:");
    ASSERT_GE(xs.size(), 3u);
    ASSERT_GE(ys.size(), 2u);
    EXPECT_LE(xs.front(), -2.0);
    EXPECT_GE(xs.back(), 6.0);
    for (double x : xs) EXPECT_TRUE(x >= -3.0 && x <= 7.0) << x;
    for (double y : ys) EXPECT_TRUE(y >= 2.0 && y <= 7.0) << y;
    EXPECT_TRUE(std::is_sorted(xs.begin(), xs.end()));

    // Without a frame: 0-based cells.
    p.frame.reset();
    write_map_svg(p, file("cells.svg"));
    const std::string cells = read_all(file("cells.svg"));
    EXPECT_NE(cells.find("x (column)"), std::string::npos);
    EXPECT_EQ(desc_numbers(cells, "x ticks:").front(), 0.0);
    EXPECT_LE(desc_numbers(cells, "x ticks:").back(), 19.0);

    // A rotated frame keeps cell axes and says so.
    frame.origin_yaw = 0.5;
    p.frame = frame;
    write_map_svg(p, file("rotated.svg"));
    EXPECT_NE(read_all(file("rotated.svg")).find("axes in cells"), std::string::npos);
}

/// Pixels of a PNG whose grey level reads as "unknown" by map_server's trinary rule.
std::size_t unknown_looking_pixels(const std::string& path) {
    const OccupancyImage img = decode_png_occupancy(read_all(path), path);
    return static_cast<std::size_t>(std::count(img.unknown.begin(), img.unknown.end(), 1));
}

TEST_F(PlotTest, UnknownCellsHaveTheirOwnColourAndLegendEntry) {
    const Grid& g = small_grid();
    MapPicture p;
    p.grid = &g;
    p.cell_px = 20;
    write_map_png(p, file("plain.png"));
    std::vector<std::uint8_t> unknown(25, 0);
    for (int x = 0; x < 5; ++x) unknown[static_cast<std::size_t>(4 * 5 + x)] = 1;  // last row
    unknown[7] = 1;  // (2, 1) is an obstacle: drawn as one
    p.unknown = &unknown;
    write_map_png(p, file("unknown.png"));
    const std::size_t before = unknown_looking_pixels(file("plain.png"));
    const std::size_t after = unknown_looking_pixels(file("unknown.png"));
    EXPECT_GE(after, before + 5 * 20 * 20) << before << " -> " << after;
    write_map_svg(p, file("unknown.svg"));
    EXPECT_NE(read_all(file("unknown.svg")).find("unknown"), std::string::npos);

    std::vector<std::uint8_t> wrong(24, 1);
    p.unknown = &wrong;
    EXPECT_THROW(write_map_png(p, file("bad.png")), ConfigError);
}

/// The pixels of two PNGs of the same size that differ (by their mean of R, G and B).
std::size_t differing_pixels(const std::string& a, const std::string& b) {
    const CostLayer x = decode_cost_image(read_all(a), a).costs;
    const CostLayer y = decode_cost_image(read_all(b), b).costs;
    EXPECT_EQ(x.width(), y.width());
    EXPECT_EQ(x.height(), y.height());
    std::size_t n = 0;
    for (std::size_t i = 0; i < x.data().size() && i < y.data().size(); ++i)
        n += x.data()[i] != y.data()[i] ? 1 : 0;
    return n;
}

TEST_F(PlotTest, CostLayerShadesTheFreeCells) {
    const Grid& g = small_grid();
    MapPicture p;
    p.grid = &g;
    p.cell_px = 20;
    p.axes = false;
    write_map_png(p, file("plain.png"));
    // All costs 0: nothing to shade, no legend entry, the same picture.
    const CostLayer zero(5, 5);
    p.costs = &zero;
    write_map_png(p, file("zero.png"));
    EXPECT_EQ(read_all(file("plain.png")), read_all(file("zero.png")));
    // The top row costs 200 (drawn), the obstacle column 254 (drawn as the obstacle it is).
    std::vector<std::uint8_t> values(25, 0);
    for (int x = 0; x < 5; ++x) values[static_cast<std::size_t>(x)] = 200;
    for (int y = 1; y < 4; ++y) values[static_cast<std::size_t>(y * 5 + 2)] = kLethalCost;
    const CostLayer costs(5, 5, values);
    p.costs = &costs;
    write_map_svg(p, file("costs.svg"));
    EXPECT_NE(read_all(file("costs.svg")).find("cost 1-252"), std::string::npos);
    // The shade follows the cost: the top row's 5 x 20 x 20 pixels change with it, no others.
    write_map_png(p, file("costs200.png"));
    for (int x = 0; x < 5; ++x) values[static_cast<std::size_t>(x)] = 100;
    const CostLayer cheaper(5, 5, values);
    p.costs = &cheaper;
    write_map_png(p, file("costs100.png"));
    const std::size_t changed = differing_pixels(file("costs200.png"), file("costs100.png"));
    EXPECT_GE(changed, 5u * 18u * 18u);
    EXPECT_LE(changed, 5u * 21u * 21u);

    const CostLayer wrong(4, 5);
    p.costs = &wrong;
    EXPECT_THROW(write_map_png(p, file("bad.png")), ConfigError);
}

TEST_F(PlotTest, MaxPxBoundsTheWholePictureOfABigMap) {
    const Grid g = test::random_grid(1500, 1100, 0.2, 11);  // 1.65 M cells
    std::vector<std::uint8_t> unknown(static_cast<std::size_t>(g.size()), 0);
    for (std::size_t i = 0; i < unknown.size(); i += 7) unknown[i] = 1;
    MapPicture p;
    p.grid = &g;
    p.unknown = &unknown;
    p.start = Cell{0, 0};
    p.goal = Cell{1499, 1099};
    p.title = "big";
    p.paths.push_back({"diagonal", {{0, 0}, {1499, 1099}}, std::nullopt, false, false});
    p.max_px = 1000;
    write_map_png(p, file("big.png"));
    const ImageSize size = png_size(file("big.png"));
    EXPECT_EQ(size, map_picture_size(p));
    EXPECT_LE(size.width, 1000);
    EXPECT_LE(size.height, 1000);
    EXPECT_GE(size.width, 600);
    EXPECT_LT(map_cell_px(p), 1.0);  // cells below a pixel, aggregated

    // A small map keeps its automatic cell size: max_px is a bound only.
    MapPicture s = sample_picture(small_grid());
    s.max_px = 1600;
    EXPECT_DOUBLE_EQ(map_cell_px(s), 40.0);
    s.max_px = 10;
    EXPECT_THROW(write_map_png(s, file("bad.png")), ConfigError);
}

TEST_F(PlotTest, BoxPlotLogAxisHasDecadeTicks) {
    BoxPlot b;
    b.title = "runtime";
    b.y_label = "runtime (ms)";
    b.groups = {{"astar", {0.02, 0.03, 0.05}}, {"aco", {150, 300, 900}}, {"zero", {0.0, -1.0}}};
    b.log_y = true;
    write_box_plot_svg(b, file("log.svg"));
    const std::string svg = read_all(file("log.svg"));
    const std::vector<double> ticks = desc_numbers(svg, "y ticks (log10 scale):");
    ASSERT_EQ(ticks.size(), 6u);  // 0.01 .. 1000
    for (std::size_t i = 0; i < ticks.size(); ++i) {
        EXPECT_NEAR(std::log10(ticks[i]), -2.0 + static_cast<double>(i), 1e-9) << ticks[i];
    }
    write_box_plot_png(b, file("log.png"), 600, 400);
    EXPECT_EQ(png_size(file("log.png")), (ImageSize{600, 400}));
}

}  // namespace
}  // namespace saco
