// Process-wide memory policy for the executables (lithoscan, lithoscan-cli, the benchmarks).
//
// The processing stages allocate and free arrays of tens of megabytes in turn (neighbour
// tables, rings, proposals, adjacency). With glibc's defaults each such array is fresh memory
// that the kernel maps in 4 KiB pages, one page fault each, and on the virtual machines this
// project runs on a fault costs 10-20 us: a 1M-point reconstruction took 160,000 faults, about
// a quarter of its time. Two glibc settings remove nearly all of them:
//   - glibc.malloc.hugetlb=1: malloc asks for transparent huge pages (madvise), one fault per
//     2 MiB; a tunable, read only when the process starts;
//   - an mmap threshold and a trim threshold of 1 GiB: freed arrays stay in the heap and are
//     reused instead of being unmapped and faulted in again.
// Measured on a 1M-point reconstruction: 160,000 faults to 9,000; 3.6 s to 2.8 s; peak memory
// about 5 % higher.
#pragma once

namespace lithoscan {

// Call first thing in main(), before any thread starts. When the huge-page tunable is not set
// yet, it re-executes the program (/proc/self/exe, same arguments) with it added to
// GLIBC_TUNABLES, once; LITHOSCAN_MEMORY_TUNING=off in the environment skips that (for a
// debugger, say). Library code never calls it: the policy belongs to the process.
void configureProcessMemory(char** argv) noexcept;

}  // namespace lithoscan
