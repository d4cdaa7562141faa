// Build time: the Eigen decompositions and product kernels the project uses, compiled once.
//
// Every translation unit that includes fdi/core/types.h sees these explicit instantiation
// declarations (`extern template`), so it does not instantiate, optimise and emit the
// non-inline members (compute, the QR/LU/SVD/Schur internals, the GEMM/GEMV/TRSM kernels) again;
// lib/src/core/eigen_instances.cpp holds the one explicit instantiation definition of each, in
// the library fdi::core (which every user of types.h links). The code is the same function either
// way (same compiler, same flags), so results are bit for bit those of an implicit instantiation;
// inline members are still inlined as before.
//
// A type not listed (another matrix type, a product variant) is instantiated implicitly where it
// is used, as before: the list is a cost measure, not a restriction (taken from `nm -C` of the
// objects of a full build: the kernels emitted in many of them). Measured with GCC 12 -O2 (user
// CPU of one compile): tests/unit/analysis/zeros_test.cpp 20.9 s -> 9.9 s, the first unity batch
// of analysis 43.5 s -> 34.9 s.
#pragma once

#include <Eigen/Dense>
#include <complex>

// FDI_EIGEN_INSTANCES(C, S): C(...) for each class template specialization, S(...) for each
// struct (the class-key must match Eigen's declaration).
#define FDI_EIGEN_INSTANCES(C, S)                                                                 \
  /* decompositions, real */                                                                      \
  C(Eigen::JacobiSVD<Eigen::MatrixXd>)                                                            \
  C(Eigen::BDCSVD<Eigen::MatrixXd>)                                                               \
  C(Eigen::HouseholderQR<Eigen::MatrixXd>)                                                        \
  C(Eigen::ColPivHouseholderQR<Eigen::MatrixXd>)                                                  \
  C(Eigen::FullPivLU<Eigen::MatrixXd>)                                                            \
  C(Eigen::PartialPivLU<Eigen::MatrixXd>)                                                         \
  C(Eigen::LLT<Eigen::MatrixXd>)                                                                  \
  C(Eigen::LDLT<Eigen::MatrixXd>)                                                                 \
  C(Eigen::EigenSolver<Eigen::MatrixXd>)                                                          \
  C(Eigen::RealSchur<Eigen::MatrixXd>)                                                            \
  C(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>)                                               \
  C(Eigen::HessenbergDecomposition<Eigen::MatrixXd>)                                              \
  C(Eigen::Tridiagonalization<Eigen::MatrixXd>)                                                   \
  /* decompositions, complex */                                                                   \
  C(Eigen::JacobiSVD<Eigen::MatrixXcd>)                                                           \
  C(Eigen::HouseholderQR<Eigen::MatrixXcd>)                                                       \
  C(Eigen::ColPivHouseholderQR<Eigen::MatrixXcd>)                                                 \
  C(Eigen::FullPivLU<Eigen::MatrixXcd>)                                                           \
  C(Eigen::PartialPivLU<Eigen::MatrixXcd>)                                                        \
  C(Eigen::ComplexEigenSolver<Eigen::MatrixXcd>)                                                  \
  C(Eigen::ComplexSchur<Eigen::MatrixXcd>)                                                        \
  C(Eigen::HessenbergDecomposition<Eigen::MatrixXcd>)                                             \
  /* product kernels, real */                                                                     \
  FDI_EIGEN_KERNELS_(S, double, false)                                                            \
  S(Eigen::internal::general_matrix_matrix_product<Eigen::Index, double, Eigen::ColMajor, false,  \
      double, Eigen::RowMajor, false, Eigen::ColMajor, 1>)                                        \
  S(Eigen::internal::general_matrix_matrix_product<Eigen::Index, double, Eigen::RowMajor, false,  \
      double, Eigen::ColMajor, false, Eigen::ColMajor, 1>)                                        \
  S(Eigen::internal::gemm_pack_rhs<double, Eigen::Index,                                          \
      Eigen::internal::const_blas_data_mapper<double, Eigen::Index, Eigen::RowMajor>,             \
      Eigen::internal::gebp_traits<double, double>::nr, Eigen::RowMajor, false, false>)           \
  S(Eigen::internal::gemm_pack_rhs<double, Eigen::Index,                                          \
      Eigen::internal::blas_data_mapper<double, Eigen::Index, Eigen::ColMajor, Eigen::Unaligned, 1>, \
      Eigen::internal::gebp_traits<double, double>::nr, Eigen::ColMajor, false, true>)            \
  S(Eigen::internal::general_matrix_vector_product<Eigen::Index, double,                          \
      Eigen::internal::const_blas_data_mapper<double, Eigen::Index, Eigen::RowMajor>,             \
      Eigen::RowMajor, false, double,                                                             \
      Eigen::internal::const_blas_data_mapper<double, Eigen::Index, Eigen::RowMajor>, false, 1>)  \
  S(Eigen::internal::general_matrix_vector_product<Eigen::Index, double,                          \
      Eigen::internal::const_blas_data_mapper<double, Eigen::Index, Eigen::ColMajor>,             \
      Eigen::ColMajor, false, double,                                                             \
      Eigen::internal::const_blas_data_mapper<double, Eigen::Index, Eigen::ColMajor>, false, 0>)  \
  S(Eigen::internal::triangular_solve_vector<double, double, Eigen::Index, Eigen::OnTheLeft,      \
      Eigen::Lower | Eigen::UnitDiag, false, Eigen::ColMajor>)                                    \
  S(Eigen::internal::triangular_solve_vector<double, double, Eigen::Index, Eigen::OnTheLeft,      \
      Eigen::Upper, false, Eigen::ColMajor>)                                                      \
  S(Eigen::internal::triangular_solve_vector<double, double, Eigen::Index, Eigen::OnTheLeft,      \
      Eigen::Upper | Eigen::UnitDiag, false, Eigen::RowMajor>)                                    \
  S(Eigen::internal::triangular_solve_vector<double, double, Eigen::Index, Eigen::OnTheLeft,      \
      Eigen::Lower, false, Eigen::RowMajor>)                                                      \
  S(Eigen::internal::gemm_pack_rhs<double, Eigen::Index,                                          \
      Eigen::internal::const_blas_data_mapper<double, Eigen::Index, Eigen::RowMajor>,             \
      Eigen::internal::gebp_traits<double, double>::nr, Eigen::RowMajor, false, true>)            \
  S(Eigen::internal::gemm_pack_lhs<double, Eigen::Index,                                          \
      Eigen::internal::blas_data_mapper<double, Eigen::Index, Eigen::ColMajor, Eigen::Unaligned, 1>, \
      Eigen::internal::gebp_traits<double, double>::mr,                                           \
      Eigen::internal::gebp_traits<double, double>::LhsProgress,                                  \
      Eigen::internal::gebp_traits<double, double>::LhsPacket4Packing, Eigen::ColMajor, false,    \
      true>)                                                                                      \
  S(Eigen::internal::triangular_solve_matrix<double, Eigen::Index, Eigen::OnTheLeft, Eigen::Lower, \
      false, Eigen::ColMajor, Eigen::ColMajor, 1>)                                                \
  S(Eigen::internal::triangular_solve_matrix<double, Eigen::Index, Eigen::OnTheRight,             \
      Eigen::Upper, false, Eigen::RowMajor, Eigen::ColMajor, 1>)                                  \
  S(Eigen::internal::selfadjoint_matrix_vector_product<double, Eigen::Index, Eigen::ColMajor,     \
      Eigen::Lower, false, false, 0>)                                                             \
  /* product kernels, complex */                                                                  \
  FDI_EIGEN_KERNELS_(S, std::complex<double>, true)                                               \
  S(Eigen::internal::gebp_kernel<std::complex<double>, std::complex<double>, Eigen::Index,        \
      Eigen::internal::blas_data_mapper<std::complex<double>, Eigen::Index, Eigen::ColMajor,      \
                                        Eigen::Unaligned, 1>,                                     \
      Eigen::internal::gebp_traits<std::complex<double>, std::complex<double>>::mr,               \
      Eigen::internal::gebp_traits<std::complex<double>, std::complex<double>>::nr, true, false>) \
  S(Eigen::internal::gemm_pack_rhs<std::complex<double>, Eigen::Index,                            \
      Eigen::internal::blas_data_mapper<std::complex<double>, Eigen::Index, Eigen::ColMajor,      \
                                        Eigen::Unaligned, 1>,                                     \
      Eigen::internal::gebp_traits<std::complex<double>, std::complex<double>>::nr,               \
      Eigen::ColMajor, false, true>)                                                              \
  S(Eigen::internal::general_matrix_vector_product<Eigen::Index, std::complex<double>,            \
      Eigen::internal::const_blas_data_mapper<std::complex<double>, Eigen::Index, Eigen::RowMajor>, \
      Eigen::RowMajor, false, std::complex<double>,                                               \
      Eigen::internal::const_blas_data_mapper<std::complex<double>, Eigen::Index, Eigen::RowMajor>, \
      true, 1>)                                                                                   \
  S(Eigen::internal::general_matrix_vector_product<Eigen::Index, std::complex<double>,            \
      Eigen::internal::const_blas_data_mapper<std::complex<double>, Eigen::Index, Eigen::RowMajor>, \
      Eigen::RowMajor, false, std::complex<double>,                                               \
      Eigen::internal::const_blas_data_mapper<std::complex<double>, Eigen::Index, Eigen::ColMajor>, \
      true, 0>)


// The kernels of one scalar type that every dense product and blocked factorization of MatrixX
// reaches: GEMM (its panel packing and micro-kernel), GEMV in both storage orders, the
// triangular products and solves of the blocked Householder and LU codes.
#define FDI_EIGEN_KERNELS_(S, T, IS_COMPLEX)                                                      \
  S(Eigen::internal::gebp_kernel<T, T, Eigen::Index,                                              \
      Eigen::internal::blas_data_mapper<T, Eigen::Index, Eigen::ColMajor, Eigen::Unaligned, 1>,   \
      Eigen::internal::gebp_traits<T, T>::mr, Eigen::internal::gebp_traits<T, T>::nr, false,      \
      false>)                                                                                     \
  S(Eigen::internal::gemm_pack_lhs<T, Eigen::Index,                                               \
      Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::ColMajor>,                  \
      Eigen::internal::gebp_traits<T, T>::mr, Eigen::internal::gebp_traits<T, T>::LhsProgress,    \
      Eigen::internal::gebp_traits<T, T>::LhsPacket4Packing, Eigen::ColMajor, false, false>)      \
  S(Eigen::internal::gemm_pack_lhs<T, Eigen::Index,                                               \
      Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::RowMajor>,                  \
      Eigen::internal::gebp_traits<T, T>::mr, Eigen::internal::gebp_traits<T, T>::LhsProgress,    \
      Eigen::internal::gebp_traits<T, T>::LhsPacket4Packing, Eigen::RowMajor, false, false>)      \
  S(Eigen::internal::gemm_pack_rhs<T, Eigen::Index,                                               \
      Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::ColMajor>,                  \
      Eigen::internal::gebp_traits<T, T>::nr, Eigen::ColMajor, false, false>)                     \
  S(Eigen::internal::general_matrix_matrix_product<Eigen::Index, T, Eigen::ColMajor, false, T,    \
      Eigen::ColMajor, false, Eigen::ColMajor, 1>)                                                \
  S(Eigen::internal::general_matrix_vector_product<Eigen::Index, T,                               \
      Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::ColMajor>, Eigen::ColMajor, \
      false, T, Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::RowMajor>, false, \
      0>)                                                                                         \
  S(Eigen::internal::general_matrix_vector_product<Eigen::Index, T,                               \
      Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::RowMajor>, Eigen::RowMajor, \
      false, T, Eigen::internal::const_blas_data_mapper<T, Eigen::Index, Eigen::ColMajor>, false, \
      0>)                                                                                         \
  S(Eigen::internal::triangular_matrix_vector_product<Eigen::Index, Eigen::Upper | Eigen::UnitDiag, \
      T, false, T, IS_COMPLEX, Eigen::RowMajor, 0>)                                               \
  S(Eigen::internal::product_triangular_matrix_matrix<T, Eigen::Index,                            \
      Eigen::Upper | Eigen::UnitDiag, true, Eigen::RowMajor, IS_COMPLEX, Eigen::ColMajor, false,  \
      Eigen::ColMajor, 1, 0>)                                                                     \
  S(Eigen::internal::product_triangular_matrix_matrix<T, Eigen::Index,                            \
      Eigen::Lower | Eigen::UnitDiag, true, Eigen::ColMajor, false, Eigen::ColMajor, false,       \
      Eigen::ColMajor, 1, 0>)                                                                     \
  S(Eigen::internal::product_triangular_matrix_matrix<T, Eigen::Index, Eigen::Upper, true,        \
      Eigen::RowMajor, false, Eigen::ColMajor, false, Eigen::ColMajor, 1, 0>)                     \
  S(Eigen::internal::product_triangular_matrix_matrix<T, Eigen::Index, Eigen::Lower, true,        \
      Eigen::ColMajor, IS_COMPLEX, Eigen::ColMajor, false, Eigen::ColMajor, 1, 0>)                \
  S(Eigen::internal::triangular_solve_matrix<T, Eigen::Index, Eigen::OnTheLeft,                   \
      Eigen::Lower | Eigen::UnitDiag, false, Eigen::ColMajor, Eigen::ColMajor, 1>)                \
  S(Eigen::internal::triangular_solve_matrix<T, Eigen::Index, Eigen::OnTheLeft, Eigen::Upper,     \
      false, Eigen::ColMajor, Eigen::ColMajor, 1>)

#define FDI_EIGEN_EXTERN_CLASS_(...) extern template class __VA_ARGS__;
#define FDI_EIGEN_EXTERN_STRUCT_(...) extern template struct __VA_ARGS__;
FDI_EIGEN_INSTANCES(FDI_EIGEN_EXTERN_CLASS_, FDI_EIGEN_EXTERN_STRUCT_)
#undef FDI_EIGEN_EXTERN_CLASS_
#undef FDI_EIGEN_EXTERN_STRUCT_
