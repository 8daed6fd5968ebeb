#include "daemon/cli/cli_suggest.hpp"

#include <algorithm>
#include <numeric>

namespace orientd {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::vector<std::string> nearest_words(std::string_view word, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  std::vector<std::pair<std::size_t, std::string>> near;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    const bool part = word.size() >= 3 && (c.find(word) != std::string::npos || word.find(c) != std::string_view::npos);
    if (d <= limit || part) near.emplace_back(d, c);
  }
  std::stable_sort(near.begin(), near.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::string> out;
  for (const auto& [d, c] : near)
    if (out.size() < 3 && std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  return out;
}

namespace {

std::string joined(const std::vector<std::string>& words, const char* sep) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : sep) + w;
  return s;
}

std::vector<std::string> flags_of(const CLI::App& app) {
  std::vector<std::string> flags;
  for (const CLI::Option* o : app.get_options()) {
    for (const auto& l : o->get_lnames()) flags.push_back("--" + l);
    for (const auto& s : o->get_snames()) flags.push_back("-" + s);
  }
  return flags;
}

}  // namespace

std::string command_line_hint(CLI::App& app, const std::vector<std::string>& args) {
  std::vector<CLI::App*> subs = app.get_subcommands([](CLI::App*) { return true; });
  std::vector<std::string> names;
  for (const CLI::App* s : subs) names.push_back(s->get_name());
  CLI::App* chosen = nullptr;
  std::string hint;
  for (const auto& arg : args) {
    if (arg.empty()) continue;
    if (arg[0] == '-') {
      const std::string flag = arg.substr(0, arg.find('='));
      const CLI::App& scope = chosen ? *chosen : app;
      if (flag == "-" || flag == "--" || scope.get_option_no_throw(flag) != nullptr) continue;
      const auto near = nearest_words(flag, flags_of(scope));
      hint += (near.empty() ? "orientd: " + flag + " is not an option" : "orientd: " + flag + ": did you mean " + joined(near, " or ") + "?") +
              (chosen ? " (orientd " + chosen->get_name() + " --help lists them)\n" : "\n");
      continue;
    }
    if (chosen) continue;  // a value or a positional of the sub-command
    const auto it = std::find(names.begin(), names.end(), arg);
    if (it != names.end()) {
      chosen = subs[static_cast<std::size_t>(it - names.begin())];
      continue;
    }
    const auto near = nearest_words(arg, names);
    if (!near.empty()) hint += "orientd: " + arg + ": did you mean " + joined(near, " or ") + "?\n";
    break;
  }
  if (!chosen) hint += "orientd: sub-commands: " + joined(names, ", ") + " (orientd SUB-COMMAND --help)\n";
  return hint;
}

}  // namespace orientd
