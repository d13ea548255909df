// The row kernels built for AVX2 (x86-64-v3); compiled with -mavx2 -mfma, used only when the
// CPU reports AVX2 (see match_kernel.cpp).
#include "detect/kernel_taps.hpp"

#if defined(__AVX2__)
#define SSL_KERNEL_ISA_NAME "avx2"
#define SSL_KERNEL_NS avx2
#define SSL_KERNEL_LANES 8
#include "detect/kernel_rows.inc"
namespace ssl::detect::detail {
const KernelSet* kernelsAvx2() { return &avx2::kSet; }
}  // namespace ssl::detect::detail
#else
namespace ssl::detect::detail {
const KernelSet* kernelsAvx2() { return nullptr; }
}  // namespace ssl::detect::detail
#endif
