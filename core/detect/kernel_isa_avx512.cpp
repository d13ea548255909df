// The row kernels built for AVX-512 (x86-64-v4); compiled with -mavx512f -mavx512bw
// -mavx512vl -mavx512dq, used only when the CPU reports them (see match_kernel.cpp).
#include "detect/kernel_taps.hpp"

#if defined(__AVX512F__)
#define SSL_KERNEL_ISA_NAME "avx512"
#define SSL_KERNEL_NS avx512
#define SSL_KERNEL_LANES 16
#include "detect/kernel_rows.inc"
namespace ssl::detect::detail {
const KernelSet* kernelsAvx512() { return &avx512::kSet; }
}  // namespace ssl::detect::detail
#else
namespace ssl::detect::detail {
const KernelSet* kernelsAvx512() { return nullptr; }
}  // namespace ssl::detect::detail
#endif
