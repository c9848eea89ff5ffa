#pragma once
/// `freeway serve`: the interactive page (editor, live planning, Box2D replay, sweep
/// browser) and its JSON API over HTTP, served by freeway itself (docs/serve.md).

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace freeway::harness {

struct ServeCommand {
  /// Scenario files (opened in the editor) and sweep output folders (DIR/results.jsonl,
  /// browsed in the sweep browser); nothing else on the disk is served.
  std::vector<std::string> paths;
  std::string host = "127.0.0.1";               ///< address to bind; loopback unless the user says otherwise
  int port = 8080;                              ///< 0: a free port (the URL printed names it)
  unsigned jobs = 2;                            ///< plan, run and picture requests at once; more answer 503
  std::size_t max_body = std::size_t{4} << 20;  ///< bytes of a request body; more answer 413
  /// s: the planner time limit of a request that sets none (or a longer one)
  double time_limit = 10.0;
};

/// Serves until SIGINT or SIGTERM. Prints "freeway serve: http://HOST:PORT/" on `out`
/// once listening. Exit 0 after a signal, 2 on bad arguments or when it cannot bind.
int serve(const ServeCommand& cmd, std::ostream& out, std::ostream& err);

}  // namespace freeway::harness
