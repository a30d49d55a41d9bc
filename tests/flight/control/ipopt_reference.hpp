#pragma once
// Reference solver for tests and the benchmark ONLY (never in the library): the NMPC
// problem of control/nmpc_problem.hpp solved by Ipopt in a multiple-shooting form
// (inputs and states as variables, Euler dynamics as equality constraints, the rate
// constraints of paper Eqs. 5-6 as hard linear inequalities, exact sparse Hessian).
// Its derivatives are written independently of the PANOC adjoint.
#include <Eigen/Core>

#include "control/nmpc_problem.hpp"

namespace mcq::control::reference {

struct IpoptResult {
  Eigen::VectorXd z;      // inputs [u_0 ... u_{N-1}]
  double cost = 0.0;      // tracking cost (same definition as NmpcProblem::trackingCost)
  int iterations = 0;
  bool success = false;
  int status = 0;         // Ipopt ApplicationReturnStatus
};

// Uses problem's data (x0, reference, u_prev, weights, bounds, model). z_init warm start
// (empty: hover).
IpoptResult solveWithIpopt(const NmpcProblem& problem, const Eigen::VectorXd& z_init = {},
                           double tol = 1e-10);

}  // namespace mcq::control::reference
