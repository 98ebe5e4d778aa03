#pragma once
// The BLAS under CHOLMOD, UMFPACK and heartcal's own supernodal LDL' (OpenBLAS on Debian), its
// thread count, and the Fortran entry points the LDL' calls.
#include <string>

extern "C" {
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const double* alpha, const double* a, const int* lda, const double* b, const int* ldb,
            const double* beta, double* c, const int* ldc);
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const double* alpha, const double* a, const int* lda, double* b,
            const int* ldb);
void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a,
            const int* lda, double* x, const int* incx);
void dgemv_(const char* trans, const int* m, const int* n, const double* alpha, const double* a,
            const int* lda, const double* x, const int* incx, const double* beta, double* y,
            const int* incy);
void sgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k,
            const float* alpha, const float* a, const int* lda, const float* b, const int* ldb,
            const float* beta, float* c, const int* ldc);
void strsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m,
            const int* n, const float* alpha, const float* a, const int* lda, float* b,
            const int* ldb);
void strsv_(const char* uplo, const char* trans, const char* diag, const int* n, const float* a,
            const int* lda, float* x, const int* incx);
void sgemv_(const char* trans, const int* m, const int* n, const float* alpha, const float* a,
            const int* lda, const float* x, const int* incx, const float* beta, float* y,
            const int* incy);
}

namespace heart {

// OpenBLAS's worker threads spin (sched_yield) for a while after every call they serve, taking
// the cores from the assembly's threads and from other jobs. BLAS therefore runs on one
// thread, and on thread_count() threads only inside a factorisation (Cholesky, LDL' or LU),
// whose dense supernodal or frontal updates gain from them (triangular solves gain little). A
// no-op when the BLAS in the process is not OpenBLAS.
void set_blas_threads(int n);

// BLAS on thread_count() threads for the life of the object, then back to one.
struct ParallelBlas {
  ParallelBlas();
  ~ParallelBlas();
  ParallelBlas(const ParallelBlas&) = delete;
  ParallelBlas& operator=(const ParallelBlas&) = delete;
};

// The kernels OpenBLAS chose, or was told by OPENBLAS_CORETYPE, to run ("Haswell",
// "Cooperlake", ...); "" when the BLAS is not OpenBLAS.
std::string blas_kernels();

// The shared library that provides BLAS's dgemm in this process (for checking that CHOLMOD
// runs on OpenBLAS rather than the reference BLAS).
std::string blas_library();

}  // namespace heart
