#include "app/cli.h"

int main(int argc, char** argv) { return superz::RunCli(argc, argv); }
