// Deterministic parallel jobs for Effort training: job i always computes the same thing from
// its own inputs and seed and writes only its own result slot, so results do not depend on
// which thread ran it or in which order.
#pragma once

#include <functional>

namespace labanseg {

// Calls job(i) for i in [0, count) on up to `threads` std::threads (the calling thread is one
// of them). The first exception thrown by a job is rethrown after every thread has joined;
// jobs not started yet are skipped once one has failed.
void run_parallel_jobs(int count, int threads, const std::function<void(int)>& job);

}  // namespace labanseg
