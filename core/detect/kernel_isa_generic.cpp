// The row kernels for the baseline ISA of the build (SSE2 on x86-64, NEON on AArch64).
#if defined(__aarch64__) || defined(__ARM_NEON)
#define SSL_KERNEL_ISA_NAME "neon"
#elif defined(__x86_64__)
#define SSL_KERNEL_ISA_NAME "sse2"
#else
#define SSL_KERNEL_ISA_NAME "generic"
#endif
#define SSL_KERNEL_NS generic
#define SSL_KERNEL_LANES 4
#include "detect/kernel_rows.inc"

namespace ssl::detect::detail {
const KernelSet* kernelsGeneric() { return &generic::kSet; }
}  // namespace ssl::detect::detail
