// The `quadsim` command line as a function: what the executable's main() runs,
// and what the Python module's `python3 -m quadsim` runs with sys.argv.
#pragma once

namespace quadsim::app {

// Parses argv (argv[0] is the program's name) and runs the command; returns the
// exit code (0 ok, 2 bad input, ...: the list is in `quadsim --help`). Installs
// the stop-signal handlers for the commands that run (SIGINT, SIGTERM, SIGHUP).
int cli_main(int argc, char** argv);

}  // namespace quadsim::app
