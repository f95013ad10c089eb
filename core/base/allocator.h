// Process-wide allocator policy for the executables (lithoscan, lithoscan-cli, benchmarks).
//
// The processing stages allocate and free arrays of tens of megabytes in turn (neighbour
// tables, rings, proposals, adjacency). glibc serves blocks above its mmap threshold with
// fresh mmap'ed pages and unmaps them on free, so every such array is paged in again, one
// fault per 4 KiB page; on the virtual machines this project runs on a fault costs several
// microseconds (a 1M-point reconstruction took 60,000 faults more, 0.4 s of 3.6 s). Keeping
// freed memory in the heap for reuse removes them, for about 5 % more peak memory.
#pragma once

namespace lithoscan {

// Call once at the start of main(), before threads start. Library code never calls it: the
// policy belongs to the process.
void keepFreedMemoryForReuse() noexcept;

}  // namespace lithoscan
