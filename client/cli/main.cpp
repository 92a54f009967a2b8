// acsmesh: command-line front end. It parses arguments and runs engine stages; exit codes:
// 0 success, 1 bad input (the message names file, place and problem), 2 usage error,
// 3 internal error.
#include <cstdio>
#include <exception>
#include <new>

#include <CLI/CLI.hpp>

#include "acsmesh/input_error.hpp"
#include "acsmesh/malloc_arenas.hpp"
#include "acsmesh/transparent_huge_pages.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  // Huge pages for malloc's large blocks: a page fault per 2 MiB, not per 4 KiB
  // (acsmesh/transparent_huge_pages.hpp). Returns only when it did not restart the program.
  acsmesh::restart_with_transparent_huge_pages(argv);
  // One job a process: one malloc arena keeps the parallel stages' freed buffers from staying
  // resident in the workers' arenas (acsmesh/malloc_arenas.hpp).
  acsmesh::use_one_malloc_arena();
  CLI::App app{"acsmesh: adaptive surface remeshing driven by an anisotropic control space"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "acsmesh 0.1.0");
  int exit_code = 0;
  acsmesh::cli::register_info_command(app, exit_code);
  acsmesh::cli::register_generate_command(app, exit_code);
  acsmesh::cli::register_eval_command(app, exit_code);
  acsmesh::cli::register_control_space_command(app, exit_code);
  acsmesh::cli::register_remesh_command(app, exit_code);
  acsmesh::cli::register_render_command(app, exit_code);
#ifdef ACSMESH_WITH_SERVICE
  acsmesh::cli::register_service_commands(app, exit_code);
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const acsmesh::InputError& e) {
    std::fprintf(stderr, "acsmesh: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "acsmesh: error: out of memory\n");
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "acsmesh: internal error: %s\n", e.what());
    return 3;
  }
  return exit_code;
}
