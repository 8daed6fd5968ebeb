// `orientd status`: asks the running daemon over its status socket (text or JSON).
#include <unistd.h>

#include <memory>
#include <string>

#include "daemon/cli/run_command.hpp"
#include "daemon/cli/subcommands.hpp"
#include "daemon/services/status_socket.hpp"

namespace orientd {
namespace {

struct StatusOptions {
  std::string socket, config;
  bool json = false;
};

int status(StatusOptions o) {
  if (o.socket.empty()) {
    if (o.config.empty() && access("/etc/orientd/orientd.toml", R_OK) == 0) o.config = "/etc/orientd/orientd.toml";
    OrientdConfig c;
    if (!load_run_config(o.config, {}, -1, c)) return 1;
    o.socket = c.status.socket;
  }
  return run_status_command(o.socket, o.json);
}

}  // namespace

Subcommand add_status_subcommand(CLI::App& parent) {
  auto* st = parent.add_subcommand("status", "ask the running daemon for its status");
  auto o = std::make_shared<StatusOptions>();
  st->add_option("--socket", o->socket, "the daemon's status socket (default: status.socket of the config)");
  st->add_option("--config", o->config,
                 "config whose status.socket to use (default: /etc/orientd/orientd.toml if present, else the built-in default)");
  st->add_flag("--json", o->json, "JSON instead of text");
  return {st, [o] { return status(*o); }};
}

}  // namespace orientd
