// quadsim: the command line (app/cli/cli.cc).
#include "app/cli/cli.h"

int main(int argc, char** argv) { return quadsim::app::cli_main(argc, argv); }
