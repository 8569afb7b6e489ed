// Vectorised (Eigen) versions of the SUNDIALS serial N_Vector operations that IDA calls on
// every step. Debian's serial vector kernels cost ~20 instructions per entry; these run at
// memory speed, which halves the cost of a step of the vehicle–track model. The data layout is
// that of the serial vector, so the vectors stay ordinary NVECTOR_SERIAL vectors.
#pragma once

#include <nvector/nvector_serial.h>

namespace railvib::vehicle_track::detail {

/// Replaces the hot operations of serial vector `v` (and of every clone made from it later).
void use_eigen_vector_ops(N_Vector v);

}  // namespace railvib::vehicle_track::detail
