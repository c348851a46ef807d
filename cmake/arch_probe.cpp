// Configure-time probe for TESSERA_ARCH=auto (CMakeLists.txt): prints the
// highest x86-64 micro-architecture level this machine's CPU runs, so that a
// build made here uses the registers it has (docs/adr/0008), and after a
// semicolon (a CMake list) "prfchw" or "noprfchw": whether the CPU has
// PREFETCHW, which no level includes (src/pipeline/prefetch.hpp).
#include <cstdio>

#include <cpuid.h>

int main() {
  __builtin_cpu_init();
  const char* level = __builtin_cpu_supports("x86-64-v4")   ? "x86-64-v4"
                      : __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3"
                                                            : "x86-64";
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  const bool prfchw = __get_cpuid(0x80000001u, &eax, &ebx, &ecx, &edx) && (ecx & (1u << 8)) != 0;
  std::printf("%s;%s", level, prfchw ? "prfchw" : "noprfchw");
  return 0;
}
