#include "saco/core/suggest.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

namespace saco {
namespace {

constexpr std::size_t kMaxNames = 5;

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

std::string_view without_dashes(std::string_view s) {
    while (!s.empty() && s.front() == '-') s.remove_prefix(1);
    return s;
}

bool starts_with_nocase(std::string_view text, std::string_view prefix) {
    if (prefix.size() > text.size()) return false;
    for (std::size_t i = 0; i < prefix.size(); ++i) {
        if (lower(text[i]) != lower(prefix[i])) return false;
    }
    return true;
}

}  // namespace

std::size_t edit_distance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    // Three rows of the dynamic programme: i-2, i-1, i.
    std::vector<std::size_t> prev2(m + 1), prev(m + 1), cur(m + 1);
    for (std::size_t j = 0; j <= m; ++j) prev[j] = j;
    for (std::size_t i = 1; i <= n; ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= m; ++j) {
            const bool same = lower(a[i - 1]) == lower(b[j - 1]);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1])) {
                cur[j] = std::min(cur[j], prev2[j - 2] + 1);
            }
        }
        std::swap(prev2, prev);
        std::swap(prev, cur);
    }
    return prev[m];
}

std::vector<std::string> closest_names(std::string_view word,
                                       const std::vector<std::string>& candidates) {
    const std::string_view core = without_dashes(word);
    const std::size_t limit = std::max<std::size_t>(1, (core.size() + 1) / 3);
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (const auto& c : candidates) {
        if (c == word) continue;
        best = std::min(best, edit_distance(word, c));
    }
    std::vector<std::string> out;
    if (best <= limit) {
        for (const auto& c : candidates) {
            if (c != word && edit_distance(word, c) == best) out.push_back(c);
        }
    }
    if (core.size() >= 3) {
        for (const auto& c : candidates) {
            const bool listed = std::find(out.begin(), out.end(), c) != out.end();
            if (!listed && c != word && starts_with_nocase(c, word)) out.push_back(c);
        }
    }
    if (out.size() > kMaxNames) out.resize(kMaxNames);
    return out;
}

std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates) {
    const std::vector<std::string> names = closest_names(word, candidates);
    if (names.empty()) return {};
    std::string text = "did you mean ";
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) text += i + 1 == names.size() ? " or " : ", ";
        text += "'" + names[i] + "'";
    }
    return text + "?";
}

}  // namespace saco
