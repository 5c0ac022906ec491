#pragma once
// "Did you mean ...": the known names closest to a mistyped one, for error messages.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace saco {

/// Optimal string alignment distance (Levenshtein with adjacent transpositions), ASCII
/// case-insensitive: insertions, deletions, substitutions and swaps of neighbours cost 1 each.
std::size_t edit_distance(std::string_view a, std::string_view b);

/// The candidates close enough to `word` to be what was meant, best first (ties in the
/// candidates' order): those at the smallest edit distance, if it is at most a third of the
/// word's length rounded (at least 1; leading dashes not counted), then those that `word` is a
/// prefix of (a word of at least 3 characters); at most 5. Empty when none is close.
std::vector<std::string> closest_names(std::string_view word,
                                       const std::vector<std::string>& candidates);

/// "did you mean 'a'?" or "did you mean 'a' or 'b'?"; empty when no candidate is close.
std::string did_you_mean(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace saco
