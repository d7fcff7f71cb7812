// What an encode may hold in memory: the machine's share, the process's peak.
#pragma once

#include <cstdint>
#include <string>

namespace meshwave {

// Physical memory, or the cgroup's limit when it is lower (containers).
uint64_t AvailableMemoryBytes();
// --max-memory's default: three quarters of AvailableMemoryBytes().
uint64_t DefaultMemoryBudget();
// The process's peak resident set so far (VmHWM), 0 where unknown.
uint64_t PeakResidentBytes();
std::string FormatBytes(uint64_t bytes);  // "1.5 GiB", "300 MiB"

}  // namespace meshwave
