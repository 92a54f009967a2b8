#pragma once
// Registration of the acsmesh subcommands; each lives in its own *_command.cpp and stores its
// process exit code in exit_code when it runs.

namespace CLI {
class App;
}

namespace acsmesh::cli {

void register_info_command(CLI::App& app, int& exit_code);
void register_generate_command(CLI::App& app, int& exit_code);
void register_eval_command(CLI::App& app, int& exit_code);
void register_control_space_command(CLI::App& app, int& exit_code);
void register_render_command(CLI::App& app, int& exit_code);
void register_remesh_command(CLI::App& app, int& exit_code);
#ifdef ACSMESH_WITH_SERVICE
// session, upload, build-acs, sources, query, export-acs, download, health (client/cli/service).
void register_service_commands(CLI::App& app, int& exit_code);
#endif

}  // namespace acsmesh::cli
