#pragma once
// Small string helpers used for user-facing messages.
#include <string>
#include <string_view>
#include <vector>

namespace capsflow {

// Edit distance counting insertions, deletions, substitutions and swaps of
// adjacent letters (optimal string alignment); case-sensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` if it is close enough to be a likely typo
// (distance <= max(1, |word|/3), case differences count as half), else "".
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// "a, b or c" for messages.
std::string join_alternatives(const std::vector<std::string>& items, std::string_view last_sep = " or ");

}  // namespace capsflow
