// The multilateration types are the estimation kernel's (nav/multilateration.hpp):
// the least-squares and the genetic solvers take and give the same ones.
#pragma once

#include "nr5g/nav/multilateration.hpp"

namespace nr5g::ue_receiver {

using nav::LeastSquaresConfig;
using nav::MlatSolution;
using nav::RangeMeasurement;
using nav::RangeModel;
using nav::solve_least_squares;

}  // namespace nr5g::ue_receiver
