// mpc_bench [problems] [seed] [switch...]: times the MPC on the benchmark's
// trot problems and prints the JSON. Switches turn one tuning choice off (or
// on) to measure what it buys: mumps (MUMPS instead of the sparse LDL^T),
// no-mehrotra, no-fast-step, no-mumps,
// no-constant, no-reoptimize, no-warm, no-scaling (nlp scaling off),
// no-mumps-scaling (MUMPS scaling off); key=value sets any Ipopt option.
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>

#include "controllers/mpc/mpc_benchmark.h"

int main(int argc, char** argv) {
  using quadsim::mpc::MpcParams;
  const int problems = argc > 1 ? std::atoi(argv[1]) : 300;
  const unsigned seed = argc > 2 ? static_cast<unsigned>(std::atoi(argv[2])) : 1;
  MpcParams params;
  auto& t = params.solver.tuning;
  for (int i = 3; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "mumps") t.linear_solver = quadsim::mpc::LinearSolver::kMumps;
    else if (s == "no-mehrotra") t.mehrotra = false;
    else if (s == "no-fast-step") t.fast_step = false;
    else if (s == "no-mumps") t.mumps_tuned = false;
    else if (s == "no-constant") t.constant_derivatives = false;
    else if (s == "no-reoptimize") t.reoptimize = false;
    else if (s == "no-warm") params.solver.warm_start = false;
    else if (s == "no-scaling") t.no_nlp_scaling = true;
    else if (s == "edges") params.solver.formulation = quadsim::mpc::QpFormulation::kConeEdges;
    else if (s == "rows") params.solver.formulation = quadsim::mpc::QpFormulation::kPyramidRows;
    else if (s == "no-mumps-scaling") t.mumps_no_scaling = true;
    else if (s.find('=') != std::string::npos) t.extra.emplace_back(s.substr(0, s.find('=')), s.substr(s.find('=') + 1));
    else {
      std::cerr << "mpc_bench: unknown switch '" << s << "'\n";
      return 2;
    }
  }
  // The report as a JSON object, one field per line.
  struct Printer {
    const char* separator = "{\n";
    void operator()(const char* key, const std::string& x) { std::cout << separator << "  \"" << key << "\": " << std::quoted(x), separator = ",\n"; }
    void operator()(const char* key, double x) { std::cout << separator << "  \"" << key << "\": " << std::setprecision(17) << x, separator = ",\n"; }
  } print;
  quadsim::mpc::run_mpc_benchmark(problems, seed, params).visit(print);
  std::cout << "\n}\n";
  return 0;
}
