#include "tolerance_warning.hpp"

#include <cstdio>

namespace acsmesh {

void warn_tolerance_not_kept(double measured, double requested) {
  std::fprintf(stderr,
               "warning: the result's sampled Hausdorff distance is %.3e of the bounding-box "
               "diagonal, beyond the requested --hausdorff %.3e (the result is written anyway)\n",
               measured, requested);
}

}  // namespace acsmesh
