#pragma once
// Open3D's ICP runs OpenMP loops whose sums (JtJ, Jtr) add up in an order that varies
// from run to run. One thread, for the parallel regions this thread starts while
// it lives, makes a registration repeat bit for bit; it also spares OpenMP's spinning
// threads on loaded cores (ICP took 3x longer with two threads than with one while four
// jobs shared this machine's two cores).

#include <omp.h>

namespace vkloco::slam {

class OneOpenMpThread {
 public:
  OneOpenMpThread() : previous_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~OneOpenMpThread() { omp_set_num_threads(previous_); }
  OneOpenMpThread(const OneOpenMpThread&) = delete;
  OneOpenMpThread& operator=(const OneOpenMpThread&) = delete;

 private:
  int previous_;
};

}  // namespace vkloco::slam
