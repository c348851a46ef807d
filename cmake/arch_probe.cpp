// Configure-time probe for TESSERA_ARCH=auto (CMakeLists.txt): prints the
// highest x86-64 micro-architecture level this machine's CPU runs, so that a
// build made here uses the registers it has (docs/adr/0008).
#include <cstdio>

int main() {
  __builtin_cpu_init();
  const char* level = __builtin_cpu_supports("x86-64-v4")   ? "x86-64-v4"
                      : __builtin_cpu_supports("x86-64-v3") ? "x86-64-v3"
                                                            : "x86-64";
  std::printf("%s", level);
  return 0;
}
