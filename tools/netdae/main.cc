// tools/netdae/main.cc: the netdae command's entry point; each subcommand lives in its own file.
#include "tools/netdae/commands.h"

int main(int argc, char** argv) { return netdae::cli::Main(argc, argv); }
