#include "eigen_vector_ops.hpp"

#include <Eigen/Core>
#include <cmath>

namespace railvib::vehicle_track::detail {

namespace {

using Map = Eigen::Map<Eigen::ArrayXd>;

Map as_array(N_Vector v) { return Map(NV_DATA_S(v), static_cast<Eigen::Index>(NV_LENGTH_S(v))); }

void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  as_array(z) = a * as_array(x) + b * as_array(y);
}
void constant(sunrealtype c, N_Vector z) { as_array(z).setConstant(c); }
void product(N_Vector x, N_Vector y, N_Vector z) { as_array(z) = as_array(x) * as_array(y); }
void quotient(N_Vector x, N_Vector y, N_Vector z) { as_array(z) = as_array(x) / as_array(y); }
void scale(sunrealtype c, N_Vector x, N_Vector z) { as_array(z) = c * as_array(x); }
void absolute(N_Vector x, N_Vector z) { as_array(z) = as_array(x).abs(); }
void inverse(N_Vector x, N_Vector z) { as_array(z) = as_array(x).inverse(); }
void add_constant(N_Vector x, sunrealtype b, N_Vector z) { as_array(z) = as_array(x) + b; }
sunrealtype dot(N_Vector x, N_Vector y) { return (as_array(x) * as_array(y)).sum(); }
sunrealtype max_norm(N_Vector x) { return NV_LENGTH_S(x) ? as_array(x).abs().maxCoeff() : 0.0; }
sunrealtype weighted_square_sum(N_Vector x, N_Vector w) { return (as_array(x) * as_array(w)).square().sum(); }
sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<double>(NV_LENGTH_S(x)));
}
sunrealtype minimum(N_Vector x) { return as_array(x).minCoeff(); }

int linear_combination(int count, sunrealtype* c, N_Vector* x, N_Vector z) {
  Map out = as_array(z);
  // z may alias x[0] (IDA uses z = x[0] + Σ c_i x_i): scale in place first, then accumulate.
  if (x[0] == z) {
    if (c[0] != 1.0) out *= c[0];
  } else {
    out = c[0] * as_array(x[0]);
  }
  for (int i = 1; i < count; ++i) out += c[i] * as_array(x[i]);
  return 0;
}

int scale_add_multi(int count, sunrealtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const Map in = as_array(x);
  for (int i = 0; i < count; ++i) as_array(z[i]) = a[i] * in + as_array(y[i]);
  return 0;
}

}  // namespace

void use_eigen_vector_ops(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvdotprod = dot;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvmin = minimum;
  ops->nvminlocal = minimum;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
}

}  // namespace railvib::vehicle_track::detail
