// ParallelFor: how the detector spreads a full frame's kernel work over threads it does not own.
#pragma once

namespace ssl::detect {

// core/ has no threads (no OS calls): the caller that owns helper threads (the homing
// service's vision thread) passes one of these to the Detector. A full frame's coarse
// response is most of its detection time (about 60% at 640x480: perf on ssl-bench), its rows are
// independent, and the vehicle's computer has cores to spare while the tracker and the
// controller wait for the frame: splitting it shortens the frame-to-thruster latency.
//
// run() must call fn(ctx, i) exactly once for every i in [0, n), from any threads, and return
// once all of them have returned. A plain function pointer and a context, not std::function:
// nothing is allocated per frame. run() is called from one thread at a time.
class ParallelFor {
 public:
  using Task = void (*)(void* ctx, int index);

  ParallelFor() = default;
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;
  ParallelFor(ParallelFor&&) = delete;
  ParallelFor& operator=(ParallelFor&&) = delete;
  virtual ~ParallelFor() = default;

  virtual void run(int n, Task fn, void* ctx) noexcept = 0;

  // A run() will follow shortly (the detector calls this before it loads a full frame):
  // threads that sleep between jobs may wake now, so that they are running when it comes.
  // Waking a thread takes a good part of a work item (measured on this machine's VM with the
  // pool in app/auv_homing: without this the helper took 3 of 8 bands).
  virtual void prepare() noexcept {}
};

}  // namespace ssl::detect
