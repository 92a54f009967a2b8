// acsmesh: command-line front end. Subcommands are added by the stages that exist.
#include <CLI/CLI.hpp>

int main(int argc, char** argv) {
  CLI::App app{"acsmesh: adaptive surface remeshing driven by an anisotropic control space"};
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  return 0;
}
