// The one wrapper of SUNDIALS (CVODES and ARKODE's ERKStep): RAII owners for the context, vectors,
// dense matrix, linear solver and integrator memories, and checked-call helpers that name the
// failing function and its flag. Quadratures (the works) need CVODES; its API is a superset of
// CVODE's.
#pragma once

#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <memory>
#include <string>

namespace burrow::rom {

/// Throws NumericalError "CVODES <what> failed: flag <name> (<flag>)" when flag < 0.
void CheckFlag(int flag, const char* what);
/// "CV_CONV_FAILURE" etc. for a CVODES return flag.
std::string CvodeFlagName(int flag);
/// Throws NumericalError "ARKODE <what> failed: flag <name> (<flag>)" when flag < 0.
void CheckArkFlag(int flag, const char* what);
/// "ARK_ERR_FAILURE" etc. for an ARKODE return flag.
std::string ArkodeFlagName(int flag);

struct SundialsContext {
  SUNContext ctx = nullptr;
  SundialsContext();
  ~SundialsContext();
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
};

struct NVectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
using NVectorPtr = std::unique_ptr<_generic_N_Vector, NVectorDeleter>;

struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
using MatrixPtr = std::unique_ptr<_generic_SUNMatrix, MatrixDeleter>;

struct LinSolDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
using LinSolPtr = std::unique_ptr<_generic_SUNLinearSolver, LinSolDeleter>;

struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};
using CvodePtr = std::unique_ptr<void, CvodeDeleter>;

struct ErkDeleter {
  void operator()(void* mem) const { ERKStepFree(&mem); }
};
using ErkPtr = std::unique_ptr<void, ErkDeleter>;

/// A serial N_Vector of length n (the data layout of N_VNew_Serial: N_VGetArrayPointer works)
/// whose arithmetic runs in Eigen kernels built with this project's flags. Why: Debian 12's
/// SUNDIALS 6.4.1 is built without optimisation (-O0: its kernels keep every loop variable on the
/// stack), and the vector operations were ~40 % of the cycle's run time with it (perf). Vectors
/// that SUNDIALS clones from this one share the kernels. Throws NumericalError if allocation fails.
NVectorPtr NewVector(sunindextype n, SUNContext ctx);

}  // namespace burrow::rom
