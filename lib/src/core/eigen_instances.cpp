// The one explicit instantiation of each Eigen decomposition and product kernel that
// fdi/core/eigen_instances.h declares extern (see there). This file is its own translation unit
// (SKIP_UNITY_BUILD_INCLUSION in lib/CMakeLists.txt): an instantiation definition must follow the
// declarations once, and its ~50 s of compilation should run beside the other batches.
#include "fdi/core/eigen_instances.h"

#define FDI_EIGEN_DEFINE_CLASS_(...) template class __VA_ARGS__;
#define FDI_EIGEN_DEFINE_STRUCT_(...) template struct __VA_ARGS__;
FDI_EIGEN_INSTANCES(FDI_EIGEN_DEFINE_CLASS_, FDI_EIGEN_DEFINE_STRUCT_)
