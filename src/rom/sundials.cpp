#include "rom/sundials.h"

#include <Eigen/Core>
#include <cmath>

#include "common/error.h"

namespace burrow::rom {
namespace {

// the serial vector operations that CVODES and ERKStep use per step, with the semantics of
// nvector_serial.c (aliasing of output and inputs allowed where it allows it)
using Array = Eigen::Map<Eigen::ArrayXd>;
Array Data(N_Vector v) { return Array(NV_DATA_S(v), NV_LENGTH_S(v)); }

void LinearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) { Data(z) = a * Data(x) + b * Data(y); }
void Const(double c, N_Vector z) { Data(z).setConstant(c); }
void Prod(N_Vector x, N_Vector y, N_Vector z) { Data(z) = Data(x) * Data(y); }
void Div(N_Vector x, N_Vector y, N_Vector z) { Data(z) = Data(x) / Data(y); }
void Scale(double c, N_Vector x, N_Vector z) { Data(z) = c * Data(x); }
void Abs(N_Vector x, N_Vector z) { Data(z) = Data(x).abs(); }
void Inv(N_Vector x, N_Vector z) { Data(z) = Data(x).inverse(); }
void AddConst(N_Vector x, double b, N_Vector z) { Data(z) = Data(x) + b; }
void Compare(double c, N_Vector x, N_Vector z) { Data(z) = (Data(x).abs() >= c).cast<double>(); }
double DotProd(N_Vector x, N_Vector y) { return (Data(x) * Data(y)).sum(); }
double MaxNorm(N_Vector x) { return NV_LENGTH_S(x) > 0 ? Data(x).abs().maxCoeff() : 0.0; }
double Min(N_Vector x) { return Data(x).minCoeff(); }
double L1Norm(N_Vector x) { return Data(x).abs().sum(); }
double WSqrSum(N_Vector x, N_Vector w) { return (Data(x) * Data(w)).square().sum(); }
double WSqrSumMask(N_Vector x, N_Vector w, N_Vector id) {
  return ((Data(id) > 0.0).cast<double>() * (Data(x) * Data(w)).square()).sum();
}
double WrmsNorm(N_Vector x, N_Vector w) { return std::sqrt(WSqrSum(x, w) / NV_LENGTH_S(x)); }
double WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) { return std::sqrt(WSqrSumMask(x, w, id) / NV_LENGTH_S(x)); }
booleantype InvTest(N_Vector x, N_Vector z) {
  Array xs = Data(x), zs = Data(z);
  bool no_zero = true;
  for (Eigen::Index i = 0; i < xs.size(); ++i) {
    if (xs[i] == 0.0) no_zero = false;
    else zs[i] = 1.0 / xs[i];
  }
  return no_zero ? SUNTRUE : SUNFALSE;
}
// z = sum_i c_i X_i; X[0] may be z
int LinearCombination(int n, double* c, N_Vector* X, N_Vector z) {
  const sunindextype len = NV_LENGTH_S(z);
  double* out = NV_DATA_S(z);
  const double* x0 = NV_DATA_S(X[0]);
  for (sunindextype j = 0; j < len; ++j) out[j] = c[0] * x0[j];
  for (int i = 1; i < n; ++i) {
    const double* xi = NV_DATA_S(X[i]);
    const double ci = c[i];
    for (sunindextype j = 0; j < len; ++j) out[j] += ci * xi[j];
  }
  return 0;
}

// Z_i = a_i x + Y_i; Y_i may be Z_i
int ScaleAddMulti(int n, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int i = 0; i < n; ++i) Data(Z[i]) = a[i] * Data(x) + Data(Y[i]);
  return 0;
}

}  // namespace

NVectorPtr NewVector(sunindextype n, SUNContext ctx) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw NumericalError("N_VNew_Serial(" + std::to_string(n) + ") failed");
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = LinearSum;
  o->nvconst = Const;
  o->nvprod = Prod;
  o->nvdiv = Div;
  o->nvscale = Scale;
  o->nvabs = Abs;
  o->nvinv = Inv;
  o->nvaddconst = AddConst;
  o->nvcompare = Compare;
  o->nvdotprod = o->nvdotprodlocal = DotProd;
  o->nvmaxnorm = o->nvmaxnormlocal = MaxNorm;
  o->nvmin = o->nvminlocal = Min;
  o->nvl1norm = o->nvl1normlocal = L1Norm;
  o->nvwsqrsumlocal = WSqrSum;
  o->nvwsqrsummasklocal = WSqrSumMask;
  o->nvwrmsnorm = WrmsNorm;
  o->nvwrmsnormmask = WrmsNormMask;
  o->nvinvtest = o->nvinvtestlocal = InvTest;
  o->nvlinearcombination = LinearCombination;
  o->nvscaleaddmulti = ScaleAddMulti;
  return v;
}

namespace {
// a flag name that SUNDIALS allocated, freed here
std::string TakeName(char* name) {
  std::string s = name ? name : "unknown";
  free(name);
  return s;
}

void Check(int flag, const char* library, const char* what, const std::string& name) {
  if (flag < 0)
    throw NumericalError(std::string(library) + " " + what + " failed: " + name + " (" + std::to_string(flag) + ")");
}
}  // namespace

std::string CvodeFlagName(int flag) { return TakeName(CVodeGetReturnFlagName(flag)); }
std::string ArkodeFlagName(int flag) { return TakeName(ERKStepGetReturnFlagName(flag)); }

void CheckFlag(int flag, const char* what) {
  if (flag < 0) Check(flag, "CVODES", what, CvodeFlagName(flag));
}

void CheckArkFlag(int flag, const char* what) {
  if (flag < 0) Check(flag, "ARKODE", what, ArkodeFlagName(flag));
}

SundialsContext::SundialsContext() {
  if (SUNContext_Create(nullptr, &ctx) != 0) throw NumericalError("SUNContext_Create failed");
}

SundialsContext::~SundialsContext() { SUNContext_Free(&ctx); }

}  // namespace burrow::rom
