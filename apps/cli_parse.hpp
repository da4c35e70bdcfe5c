#pragma once
// The command line of every app: a bad option or value exits 2, as every other bad input does
// (CLI11's own exit codes are 100 and above), and --help exits 0.
//   if (const int rc = apps::parse_command_line(app, argc, argv); rc >= 0) return rc;
#include <CLI/CLI.hpp>

namespace apps {

inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return -1;  // parsed: go on
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // app.exit prints the message (help or error)
  }
}

}  // namespace apps
