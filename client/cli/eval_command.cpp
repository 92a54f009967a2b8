// `acsmesh eval table1 [--json] [--seed N]`: reproduces the paper's Table 1 on generated T1.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "acsmesh/table1_evaluation.hpp"
#include "commands.hpp"

namespace acsmesh::cli {

void register_eval_command(CLI::App& app, int& exit_code) {
  auto options = std::make_shared<Table1Options>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("eval", "Reproduce the paper's evaluations");
  cmd->require_subcommand(1);
  CLI::App* t1 = cmd->add_subcommand(
      "table1", "Table 1: INT/AVE control spaces from F, 0, 01, 012 sources on T1, compared by delta");
  t1->add_flag("--json", *json, "Print JSON instead of the table");
  t1->add_option("--seed", options->seed, "T1 generator seed")->default_val(1);
  t1->add_flag("!--no-reuse-checks", options->reuse_checks,
               "Reuse fits in 01/012 without the additional checks (the paper's naive reuse)");
  t1->callback([options, json, &exit_code] {
    Table1Result result = evaluate_table1(*options);
    std::cout << (*json ? to_json(result) + "\n" : to_text(result));
    exit_code = 0;
  });
}

}  // namespace acsmesh::cli
