#include "base/allocator.h"

#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace lithoscan {

void configureProcessMemory(char** argv) noexcept {
#if defined(__GLIBC__) && defined(__linux__)
    const char* mode = std::getenv("LITHOSCAN_MEMORY_TUNING");
    if (mode && std::strcmp(mode, "off") == 0) return;
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    const bool hasHugePages = tunables && std::strstr(tunables, "glibc.malloc.hugetlb");
    // The marker keeps a glibc that ignores the tunable from re-executing forever.
    if (!hasHugePages && !std::getenv("LITHOSCAN_MEMORY_TUNED") && argv && argv[0]) {
        std::string value = tunables && *tunables ? std::string(tunables) + ":" : std::string();
        value += "glibc.malloc.hugetlb=1";
        if (setenv("GLIBC_TUNABLES", value.c_str(), 1) == 0 && setenv("LITHOSCAN_MEMORY_TUNED", "1", 1) == 0)
            execv("/proc/self/exe", argv);
        // execv returns only on failure: go on with the defaults.
    }
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
#else
    (void)argv;
#endif
}

}  // namespace lithoscan
