// Mistyped sub-commands and flags get the nearest valid ones; nothing is suggested for a word far
// from every candidate; with no sub-command the list of them is printed.
#include "daemon/cli/cli_suggest.hpp"

#include <gtest/gtest.h>

using namespace orientd;

TEST(CliSuggest, EditDistance) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("duration", "duraton"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
}

TEST(CliSuggest, NearestWords) {
  const std::vector<std::string> subs = {"run", "replay", "latency", "check-config", "status"};
  EXPECT_EQ(nearest_words("runn", subs), std::vector<std::string>{"run"});
  EXPECT_EQ(nearest_words("check", subs), std::vector<std::string>{"check-config"});
  EXPECT_TRUE(nearest_words("xyzzyq", subs).empty());
}

namespace {
struct TestApp {
  CLI::App app{"t"};
  double duration = 0;
  std::string config;
  TestApp() {
    app.require_subcommand(1);
    auto* run = app.add_subcommand("run", "run");
    run->add_option("--duration", duration, "s");
    run->add_option("--config", config, "file");
    app.add_subcommand("replay", "replay");
  }
};
}  // namespace

TEST(CliSuggest, HintForAMistypedFlag) {
  TestApp t;
  const std::string h = command_line_hint(t.app, {"run", "--duraton", "5"});
  EXPECT_NE(h.find("--duraton: did you mean --duration?"), std::string::npos) << h;
  EXPECT_EQ(h.find("sub-commands:"), std::string::npos) << h;
  const std::string eq = command_line_hint(t.app, {"run", "--confg=x.toml"});
  EXPECT_NE(eq.find("did you mean --config?"), std::string::npos) << eq;
}

TEST(CliSuggest, HintForAMistypedSubcommand) {
  TestApp t;
  const std::string h = command_line_hint(t.app, {"rnu", "--duration", "5"});
  EXPECT_NE(h.find("rnu: did you mean run?"), std::string::npos) << h;
  EXPECT_NE(h.find("sub-commands: run, replay"), std::string::npos) << h;
  const std::string none = command_line_hint(t.app, {});
  EXPECT_NE(none.find("sub-commands: run, replay"), std::string::npos) << none;
}
