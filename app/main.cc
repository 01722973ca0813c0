// quadsim: the command line (app/cli.cc).
#include "app/cli.h"

int main(int argc, char** argv) { return quadsim::app::cli_main(argc, argv); }
