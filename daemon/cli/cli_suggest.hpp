// "Did you mean": the nearest valid sub-command or flag for a mistyped one on the command line,
// and the list of sub-commands when none was recognised. CLI11 itself only says "The following
// arguments were not expected" or "A subcommand is required".
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace orientd {

// Levenshtein distance (insert, delete, substitute: 1 each).
std::size_t edit_distance(std::string_view a, std::string_view b);
// The candidates nearest to `word`, if near enough to be a typo (distance ≤ max(2, |word| / 3)),
// or containing it / contained in it; best first, at most 3.
std::vector<std::string> nearest_words(std::string_view word, const std::vector<std::string>& candidates);
// One or more lines to print after CLI11's own error for `args` (argv without argv[0]): "did you
// mean" for each unknown flag or sub-command, and the sub-commands if none was given.
std::string command_line_hint(CLI::App& app, const std::vector<std::string>& args);

}  // namespace orientd
