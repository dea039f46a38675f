#include "rom/sundials.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "common/error.h"

namespace burrow::rom {
namespace {

// the serial vector operations that CVODES and ERKStep use per step, with the semantics of
// nvector_serial.c (aliasing of output and inputs allowed where it allows it)
using Array = Eigen::Map<Eigen::ArrayXd>;
Array Data(N_Vector v) { return Array(NV_DATA_S(v), NV_LENGTH_S(v)); }

// Element-wise kernels run with the length as a compile-time constant for the cycle's vectors
// (6 and 7 in CVODES, 8 in ERKStep): Eigen's run-time length code (alignment peeling, tails) cost
// more than the arithmetic at these lengths. Element-wise results do not depend on the length's
// type; the reductions below keep the run-time form so that their order of summation stays.
template <int Length>
using FixedArray = Eigen::Map<Eigen::Array<double, Length, 1>>;
template <class Kernel>
void ElementWise(N_Vector z, Kernel&& kernel) {
  switch (NV_LENGTH_S(z)) {
    case 6: kernel([](N_Vector v) { return FixedArray<6>(NV_DATA_S(v)); }); break;
    case 7: kernel([](N_Vector v) { return FixedArray<7>(NV_DATA_S(v)); }); break;
    case 8: kernel([](N_Vector v) { return FixedArray<8>(NV_DATA_S(v)); }); break;
    default: kernel([](N_Vector v) { return Data(v); }); break;
  }
}

void LinearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  ElementWise(z, [&](auto D) { D(z) = a * D(x) + b * D(y); });
}
void Const(double c, N_Vector z) { ElementWise(z, [&](auto D) { D(z).setConstant(c); }); }
void Prod(N_Vector x, N_Vector y, N_Vector z) { ElementWise(z, [&](auto D) { D(z) = D(x) * D(y); }); }
void Div(N_Vector x, N_Vector y, N_Vector z) { ElementWise(z, [&](auto D) { D(z) = D(x) / D(y); }); }
void Scale(double c, N_Vector x, N_Vector z) { ElementWise(z, [&](auto D) { D(z) = c * D(x); }); }
void Abs(N_Vector x, N_Vector z) { ElementWise(z, [&](auto D) { D(z) = D(x).abs(); }); }
void Inv(N_Vector x, N_Vector z) { ElementWise(z, [&](auto D) { D(z) = D(x).inverse(); }); }
void AddConst(N_Vector x, double b, N_Vector z) { ElementWise(z, [&](auto D) { D(z) = D(x) + b; }); }
void Compare(double c, N_Vector x, N_Vector z) {
  ElementWise(z, [&](auto D) { D(z) = (D(x).abs() >= c).template cast<double>(); });
}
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
// z = sum_i c_i X_i; any X_i may be z (each element is read before it is written). ERKStep calls
// this for every stage and the interpolant (~8 per step, up to 8 vectors): the sums are kept in
// registers, in chunks of 8 elements, and for the cycle's lengths (Length > 0, a compile-time
// constant) in one unrolled chunk; the order of operations per element is that of a plain loop.
template <int Length>  // 0: the length is read at run time
void LinearCombinationOf(int n, const double* c, N_Vector* X, N_Vector z) {
  constexpr int kChunk = 8;
  static_assert(Length <= kChunk, "one chunk for a fixed length");
  const sunindextype len = Length > 0 ? Length : NV_LENGTH_S(z);
  double* out = NV_DATA_S(z);
  for (sunindextype j0 = 0; j0 < len; j0 += kChunk) {
    const int m = Length > 0 ? Length : int(std::min<sunindextype>(kChunk, len - j0));
    double acc[kChunk];
    const double* x0 = NV_DATA_S(X[0]) + j0;
    for (int j = 0; j < m; ++j) acc[j] = c[0] * x0[j];
    for (int i = 1; i < n; ++i) {
      const double* xi = NV_DATA_S(X[i]) + j0;
      for (int j = 0; j < m; ++j) acc[j] += c[i] * xi[j];
    }
    for (int j = 0; j < m; ++j) out[j0 + j] = acc[j];
  }
}

int LinearCombination(int n, double* c, N_Vector* X, N_Vector z) {
  switch (NV_LENGTH_S(z)) {
    case 6: LinearCombinationOf<6>(n, c, X, z); break;
    case 7: LinearCombinationOf<7>(n, c, X, z); break;
    case 8: LinearCombinationOf<8>(n, c, X, z); break;
    default: LinearCombinationOf<0>(n, c, X, z); break;
  }
  return 0;
}

// Z_i = a_i x + Y_i; Y_i may be Z_i
int ScaleAddMulti(int n, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  ElementWise(x, [&](auto D) {
    for (int i = 0; i < n; ++i) D(Z[i]) = a[i] * D(x) + D(Y[i]);
  });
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
