// Subcommands of the `adam` executable. Each takes the arguments after `adam`
// (argv[0] is the subcommand's name) and returns the process exit code:
// 0 success, 1 an invalid robot or a failed run, 2 a usage or parse error.
#pragma once

namespace adam::cli {

int run_check(int argc, char** argv);     ///< adam check FILE [--json] [--sweep]
int run_fmt(int argc, char** argv);       ///< adam fmt FILE [-i] [--check] [--expand]
int run_optimize(int argc, char** argv);  ///< adam optimize FILE --params LIST [--algorithm NAME] [--evals N]
int run_simulate(int argc, char** argv);  ///< adam simulate FILE [--time T] [--dt DT] [--json] [--record traj.json]
int run_bench(int argc, char** argv);     ///< adam bench sim [--json] [--steps N] [--repeats R]

}  // namespace adam::cli
