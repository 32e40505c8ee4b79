// Subcommands of the `adam` executable. Each takes the arguments after `adam`
// (argv[0] is the subcommand's name) and returns the process exit code:
// 0 success, 1 an invalid robot or a failed run, 2 a usage or parse error.
#pragma once

namespace adam::cli {

int run_check(int argc, char** argv);     ///< adam check FILE [--json] [--sweep]
int run_fmt(int argc, char** argv);       ///< adam fmt FILE [-i] [--check] [--expand]
int run_bench_suite(int argc, char** argv);  ///< adam bench suite [--out DIR] [--seeds N] [--budget N] ...
int run_optimize(int argc, char** argv);  ///< adam optimize FILE --params LIST [--algorithm NAME] [--evals N]
int run_simulate(int argc, char** argv);
int run_fidelity(int argc, char** argv);  ///< adam fidelity FILE [--time T] [--trials K] [--json]
int run_simulate_unused_(int, char**);  ///< adam simulate FILE [--time T] [--dt DT] [--json] [--record traj.json]
int run_evolve(int argc, char** argv);    ///< adam evolve [--pop N] [--mut R] [--generations G] [--out DIR] [--resume DIR] ...
int run_view(int argc, char** argv);     ///< adam view FILE [--out page.html] [--time T]
int run_render(int argc, char** argv);   ///< adam render FILE out.png [--at T] [--size WxH]
int run_export(int argc, char** argv);    ///< adam export FILE --format mjcf|urdf [-o OUT] [--force]
int run_bench(int argc, char** argv);     ///< adam bench sim [--json] [--steps N] [--repeats R]
int run_bench_mpi(int argc, char** argv); ///< adam bench mpi [--pop N] [--time T] [--repeats R] (under mpirun)

}  // namespace adam::cli
