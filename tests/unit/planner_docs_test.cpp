// The planner pages under docs/planners agree with the registry (what `saco planners` prints):
// every parameter of every registered planner has a row in its page's parameter table with the
// same default and range, no row documents a parameter the planner does not have, and the
// defaults the prose states ("Defaults: ... T = 400 ... K = 50") are the registry's.
//
// A planner's page is docs/planners/<name>.md, or the page whose title names it in backticks
// (astar.md covers the A* family). Tables are found by their header: a `key` and a `default`
// column, a `range` column, in any order and with or without a `paper` column. A page that says
// "All of `aco`'s (...)" takes the rows it does not have from that planner's page. Numbers are
// compared as numbers ("1e9" == 1000000000), flags as 0/1, choices by name.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "saco/planners/registry.hpp"
#include "support/test_support.hpp"

namespace saco {
namespace {

namespace fs = std::filesystem;

fs::path docs_dir() { return fs::path(SACO_SOURCE_DIR) / "docs" / "planners"; }

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string trim(std::string s) {
    const auto not_space = [](unsigned char c) { return !std::isspace(c); };
    s.erase(s.begin(), std::find_if(s.begin(), s.end(), not_space));
    s.erase(std::find_if(s.rbegin(), s.rend(), not_space).base(), s.end());
    return s;
}

/// Removes backticks and surrounding spaces: "`ants`" -> "ants".
std::string plain(std::string s) {
    s.erase(std::remove(s.begin(), s.end(), '`'), s.end());
    return trim(s);
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// The cells of a Markdown table row ("| a | b |" -> {"a", "b"}); '|' inside backticks and
/// "\|" do not split.
std::vector<std::string> cells_of(const std::string& line) {
    std::vector<std::string> cells;
    std::string cur;
    bool code = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (c == '`') code = !code;
        if (c == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
            cur += '|';
            ++i;
            continue;
        }
        if (c == '|' && !code) {
            cells.push_back(trim(cur));
            cur.clear();
            continue;
        }
        cur += c;
    }
    if (!trim(cur).empty()) cells.push_back(trim(cur));
    if (!cells.empty() && cells.front().empty()) cells.erase(cells.begin());
    return cells;
}

struct DocRow {
    std::string key, paper, default_text, range_text;
    std::string page;  // file name, for messages
    int line = 0;
};

/// The parameter rows of every parameter table of a page, by key.
std::map<std::string, DocRow> parameter_rows(const fs::path& page) {
    std::map<std::string, DocRow> rows;
    std::istringstream in(slurp(page));
    std::string line;
    int n = 0;
    int key_col = -1, paper_col = -1, default_col = -1, range_col = -1;
    bool in_table = false;
    while (std::getline(in, line)) {
        ++n;
        const std::string t = trim(line);
        if (t.empty() || t[0] != '|') {
            in_table = false;
            continue;
        }
        const std::vector<std::string> cells = cells_of(t);
        if (!in_table) {  // a header row
            in_table = true;
            key_col = paper_col = default_col = range_col = -1;
            for (std::size_t i = 0; i < cells.size(); ++i) {
                const std::string h = lower(plain(cells[i]));
                if (h == "key") key_col = static_cast<int>(i);
                if (h == "paper") paper_col = static_cast<int>(i);
                if (h == "default") default_col = static_cast<int>(i);
                if (h == "range") range_col = static_cast<int>(i);
            }
            continue;
        }
        if (key_col < 0 || default_col < 0 || range_col < 0) continue;  // not a parameter table
        if (t.find("---") != std::string::npos && t.find_first_not_of("|-: ") == std::string::npos)
            continue;  // the separator row
        const auto at = [&](int col) {
            return col >= 0 && col < static_cast<int>(cells.size()) ? cells[col] : std::string();
        };
        DocRow r;
        r.key = plain(at(key_col));
        r.paper = plain(at(paper_col));
        r.default_text = plain(at(default_col));
        r.range_text = plain(at(range_col));
        r.page = page.filename().string();
        r.line = n;
        if (!r.key.empty()) rows.emplace(r.key, r);
    }
    return rows;
}

/// docs/planners/<name>.md, or the page whose title ("# ...") names `name` in backticks.
std::optional<fs::path> page_of(const std::string& name) {
    const fs::path own = docs_dir() / (name + ".md");
    if (fs::exists(own)) return own;
    std::vector<fs::path> pages;
    for (const auto& e : fs::directory_iterator(docs_dir())) {
        if (e.path().extension() == ".md") pages.push_back(e.path());
    }
    std::sort(pages.begin(), pages.end());
    for (const fs::path& p : pages) {
        std::istringstream in(slurp(p));
        std::string title;
        while (std::getline(in, title) && title.rfind("# ", 0) != 0) {
        }
        if (title.find("`" + name + "`") != std::string::npos) return p;
    }
    return std::nullopt;
}

/// A number as the docs write it: "1e9", "-1", "0.05", "inf"; nullopt otherwise.
std::optional<double> number(const std::string& text) {
    const std::string s = plain(text);
    if (s == "inf" || s == "+inf") return std::numeric_limits<double>::infinity();
    if (s == "-inf") return -std::numeric_limits<double>::infinity();
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) return std::nullopt;
    return v;
}

bool same_number(double a, double b) {
    if (std::isinf(a) || std::isinf(b)) return a == b;
    return std::abs(a - b) <= 1e-12 * std::max({1.0, std::abs(a), std::abs(b)});
}

/// Names of a choice or flag range: "a, b, c", "a|b|c", "a/b".
std::set<std::string> names(const std::string& text) {
    std::set<std::string> out;
    std::string cur;
    for (const char c : plain(text) + ",") {
        if (c == ',' || c == '|' || c == '/') {
            if (!trim(cur).empty()) out.insert(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    return out;
}

std::string type_name(ParamType t) {
    switch (t) {
        case ParamType::Int:
            return "integer";
        case ParamType::Real:
            return "real";
        case ParamType::Bool:
            return "flag";
        case ParamType::Choice:
            return "choice";
    }
    return "?";
}

/// "" when the row agrees with the spec, else what differs.
std::string compare(const ParamSpec& spec, const DocRow& row) {
    std::string problems;
    const auto add = [&](const std::string& what) {
        problems += (problems.empty() ? "" : "; ") + what;
    };
    const std::string registry = " (`saco planners`: default " + spec.default_text() + ", range " +
                                 spec.range_text() + ", " + type_name(spec.type) + ")";
    switch (spec.type) {
        case ParamType::Int:
        case ParamType::Real: {
            const auto def = number(row.default_text);
            if (!def || !same_number(*def, spec.default_value))
                add("default '" + row.default_text + "' in the docs" + registry);
            const std::string r = plain(row.range_text);
            std::optional<double> lo, hi;
            if (r == "any") {
                lo = -std::numeric_limits<double>::infinity();
                hi = std::numeric_limits<double>::infinity();
            } else if (r.size() > 2 && r.front() == '[' && r.back() == ']') {
                const std::size_t comma = r.find(',');
                if (comma != std::string::npos) {
                    lo = number(r.substr(1, comma - 1));
                    hi = number(r.substr(comma + 1, r.size() - comma - 2));
                }
            }
            if (!lo || !hi || !same_number(*lo, spec.min) || !same_number(*hi, spec.max))
                add("range '" + row.range_text + "' in the docs" + registry);
            break;
        }
        case ParamType::Bool: {
            const auto def = number(row.default_text);
            const bool def_ok = (def && same_number(*def, spec.default_value)) ||
                                (row.default_text == "true" && spec.default_value == 1.0) ||
                                (row.default_text == "false" && spec.default_value == 0.0);
            if (!def_ok) add("default '" + row.default_text + "' in the docs" + registry);
            if (names(row.range_text) != std::set<std::string>{"0", "1"})
                add("range '" + row.range_text + "' in the docs, expected 0/1" + registry);
            break;
        }
        case ParamType::Choice: {
            if (row.default_text != spec.default_text())
                add("default '" + row.default_text + "' in the docs" + registry);
            const std::set<std::string> want(spec.choices.begin(), spec.choices.end());
            if (names(row.range_text) != want)
                add("choices '" + row.range_text + "' in the docs" + registry);
            break;
        }
    }
    return problems;
}

/// The rows that document `name`: its page's tables, plus those of a planner the page refers
/// to with "All of `other`'s".
std::map<std::string, DocRow> rows_for(const fs::path& page) {
    std::map<std::string, DocRow> rows = parameter_rows(page);
    static const std::regex inherit("All of `([A-Za-z0-9_-]+)`'s");
    const std::string text = slurp(page);
    for (std::sregex_iterator it(text.begin(), text.end(), inherit), end; it != end; ++it) {
        const auto other = page_of((*it)[1].str());
        if (!other || *other == page) continue;
        for (const auto& [key, row] : parameter_rows(*other)) rows.emplace(key, row);
    }
    return rows;
}

class PlannerDocs : public ::testing::TestWithParam<std::string> {};

TEST_P(PlannerDocs, ParameterTableMatchesTheRegistry) {
    const PlannerInfo& info = find_planner(GetParam());
    const auto page = page_of(info.name);
    if (!page) {
        ADD_FAILURE() << "planner '" << info.name << "' has no page: expected docs/planners/"
                      << info.name << ".md (or a page whose title names `" << info.name
                      << "`), documenting its " << info.params.size() << " parameters";
        return;
    }
    const std::string where = "docs/planners/" + page->filename().string();
    const std::map<std::string, DocRow> rows = rows_for(*page);
    std::set<std::string> keys;
    for (const ParamSpec& spec : info.params) {
        keys.insert(spec.key);
        const auto it = rows.find(spec.key);
        if (it == rows.end()) {
            ADD_FAILURE() << where << ": parameter '" << spec.key << "' of planner '" << info.name
                          << "' is not documented (`saco planners`: default " << spec.default_text()
                          << ", range " << spec.range_text() << ")";
            continue;
        }
        const std::string problem = compare(spec, it->second);
        EXPECT_TRUE(problem.empty())
            << "docs/planners/" << it->second.page << ":" << it->second.line << ": planner '"
            << info.name << "', parameter '" << spec.key << "': " << problem;
    }
    // Rows of the planner's own page that name no parameter it has (stale docs). A shared page
    // (astar.md) documents several planners: only a page of the planner's own name is checked.
    if (page->stem() == info.name) {
        for (const auto& [key, row] : parameter_rows(*page)) {
            EXPECT_TRUE(keys.count(key) > 0)
                << "docs/planners/" << row.page << ":" << row.line << ": documents parameter '"
                << key << "', which planner '" << info.name << "' does not have";
        }
    }
    if (info.params.empty()) {
        // A planner without parameters says so on its page.
        const std::string text = lower(slurp(*page));
        EXPECT_TRUE(text.find("no parameters") != std::string::npos || !rows.empty())
            << where << ": planner '" << info.name << "' has no parameters; the page says neither "
            << "that nor lists any";
    }
}

// "Defaults: Table 2 (M = 40, alpha = 2, ...) ... T = 400 ... K = 50": in a paragraph that
// begins with "Defaults", and in any sentence about the stagnation stop's default, every
// "SYMBOL = NUMBER" whose symbol is a parameter's paper symbol (the table's `paper` column) must
// be that parameter's default. Returns one message per disagreement; counts the claims checked.
std::vector<std::string> prose_problems(const std::string& page_text,
                                        const std::map<std::string, const ParamSpec*>& by_symbol,
                                        int& checked) {
    // Paragraphs: runs of non-empty lines outside tables and indented code.
    std::vector<std::pair<int, std::string>> paragraphs;
    {
        std::istringstream in(page_text);
        std::string line, cur;
        int n = 0, first = 0;
        while (std::getline(in, line)) {
            ++n;
            const std::string t = trim(line);
            const bool text = !t.empty() && t[0] != '|' && line.rfind("    ", 0) != 0;
            if (text) {
                if (cur.empty()) first = n;
                cur += (cur.empty() ? "" : " ") + t;
            } else if (!cur.empty()) {
                paragraphs.emplace_back(first, cur);
                cur.clear();
            }
        }
        if (!cur.empty()) paragraphs.emplace_back(first, cur);
    }
    static const std::regex assignment(R"(\b([A-Za-z]+) = (-?[0-9][0-9.eE+-]*))");
    std::vector<std::string> problems;
    for (const auto& [line, text] : paragraphs) {
        std::vector<std::string> scopes;
        if (text.rfind("Defaults", 0) == 0) {
            scopes.push_back(text);
        } else {
            // Sentences that state the stagnation stop's default.
            std::size_t start = 0;
            while (start < text.size()) {
                std::size_t end = text.find(". ", start);
                if (end == std::string::npos) end = text.size();
                const std::string sentence = lower(text.substr(start, end - start));
                if (sentence.find("stagnation") != std::string::npos &&
                    sentence.find("default") != std::string::npos)
                    scopes.push_back(text.substr(start, end - start));
                start = end + 2;
            }
        }
        for (const std::string& scope : scopes) {
            for (std::sregex_iterator it(scope.begin(), scope.end(), assignment), end; it != end;
                 ++it) {
                const std::string symbol = (*it)[1].str();
                std::string value = (*it)[2].str();
                while (!value.empty() && (value.back() == '.' || value.back() == '-'))
                    value.pop_back();
                const auto spec = by_symbol.find(symbol);
                const auto v = number(value);
                if (spec == by_symbol.end() || !v) continue;
                ++checked;
                if (!same_number(*v, spec->second->default_value)) {
                    problems.push_back(std::to_string(line) + ": the prose says " + symbol + " = " +
                                       value + " (" + spec->second->key +
                                       "), `saco planners` says default " +
                                       spec->second->default_text());
                }
            }
        }
    }
    return problems;
}

TEST_P(PlannerDocs, DefaultsInTheProseMatchTheRegistry) {
    const PlannerInfo& info = find_planner(GetParam());
    const auto page = page_of(info.name);
    if (!page || page->stem() != info.name) return;  // no page (reported above) or a shared one
    std::map<std::string, const ParamSpec*> by_symbol;
    for (const auto& [key, row] : rows_for(*page)) {
        for (const ParamSpec& spec : info.params) {
            if (spec.key == key && !row.paper.empty() && row.paper != "-")
                by_symbol[row.paper] = &spec;
        }
    }
    int checked = 0;
    for (const std::string& problem : prose_problems(slurp(*page), by_symbol, checked)) {
        ADD_FAILURE() << "docs/planners/" << page->filename().string() << ":" << problem
                      << " (planner '" << info.name << "')";
    }
    RecordProperty("prose_defaults_checked", checked);
}

INSTANTIATE_TEST_SUITE_P(AllPlanners, PlannerDocs, ::testing::ValuesIn(test::planner_names()),
                         test::PlannerTestName{});

// The checks above must be able to fail: a row with another default or range is reported.
TEST(PlannerDocsSelfTest, ComparisonCatchesDifferences) {
    ParamSpec real{"q", ParamType::Real, 1e9, 0, 1e12, "", {}, {}, {}};
    EXPECT_EQ(compare(real, DocRow{"q", "Q", "1e9", "[0, 1e12]", "x.md", 1}), "");
    EXPECT_EQ(compare(real, DocRow{"q", "Q", "1000000000", "[0, 1000000000000]", "x.md", 1}), "");
    EXPECT_NE(compare(real, DocRow{"q", "Q", "1e8", "[0, 1e12]", "x.md", 1}), "");
    EXPECT_NE(compare(real, DocRow{"q", "Q", "1e9", "[0, 1e9]", "x.md", 1}), "");
    EXPECT_NE(compare(real, DocRow{"q", "Q", "1e9", "any", "x.md", 1}), "");
    ParamSpec flag{"prune", ParamType::Bool, 1, 0, 1, "", {}, {}, {}};
    EXPECT_EQ(compare(flag, DocRow{"prune", "-", "1", "0/1", "x.md", 1}), "");
    EXPECT_NE(compare(flag, DocRow{"prune", "-", "0", "0/1", "x.md", 1}), "");
    ParamSpec choice{"goal", ParamType::Choice, 1, 0, 1, "", {"euclid", "field"}, {}, {}};
    EXPECT_EQ(compare(choice, DocRow{"goal", "-", "field", "euclid, field", "x.md", 1}), "");
    EXPECT_NE(compare(choice, DocRow{"goal", "-", "euclid", "euclid, field", "x.md", 1}), "");
    EXPECT_NE(compare(choice, DocRow{"goal", "-", "field", "euclid, field, line", "x.md", 1}), "");
    EXPECT_EQ(cells_of("| `a` | b `x|y` | c |"), (std::vector<std::string>{"`a`", "b `x|y`", "c"}));

    ParamSpec stagnation{"stagnation", ParamType::Int, 50, 0, 1e7, "", {}, {}, {}};
    ParamSpec ants{"ants", ParamType::Int, 40, 1, 1e5, "", {}, {}, {}};
    const std::map<std::string, const ParamSpec*> symbols = {{"K", &stagnation}, {"M", &ants}};
    int checked = 0;
    EXPECT_TRUE(
        prose_problems("Defaults: M = 40 and the stagnation stop K = 50.\n", symbols, checked)
            .empty());
    EXPECT_EQ(checked, 2);
    EXPECT_EQ(prose_problems("Defaults: M = 40, K = 15.\n", symbols, checked).size(), 1u);
    EXPECT_EQ(prose_problems("Text.\n\nThe stagnation stop is off by default (K = 0). Other.\n",
                             symbols, checked)
                  .size(),
              1u);
    EXPECT_TRUE(
        prose_problems("A table:\n\n| K = 3 |\n\nK = 15 in round 8.\n", symbols, checked).empty());
}

}  // namespace
}  // namespace saco
