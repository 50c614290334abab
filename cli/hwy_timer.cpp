// Start-up: Debian 12's libhwy.so (Highway 1.0.3) measures its timer's resolution in a static
// constructor of nanobenchmark.cc, a busy loop of ~3-4 ms that runs before main() in every process
// that links Highway, though only hwy::Measure (nanobenchmark) ever reads the result. Upstream
// deferred the call to first use in google/highway PR #2440 (2025). The constructor calls it
// through the PLT, so this definition in the executable interposes on the library's and the
// constructor takes the value below. The CLI never runs nanobenchmark (its benchmarks are Google
// Benchmark, in another executable), so no result depends on the value. bench/startup measures it.
#include <cstdint>

namespace hwy::platform {
uint64_t TimerResolution() { return 1; }  // one tick: nanobenchmark's smallest valid resolution
}  // namespace hwy::platform
