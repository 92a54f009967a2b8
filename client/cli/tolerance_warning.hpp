#pragma once
// The remesh commands' warning when the sampled Hausdorff distance of a result passed the
// `--hausdorff` tolerance asked for: the remesher aims well inside it, but where an output
// triangle spans a narrow ridge it can stay beyond it (docs/remeshing.md). The result is kept.

namespace acsmesh {

// Prints the warning on stderr when requested > 0 and measured > requested (both × D).
void warn_when_beyond_tolerance(double measured, double requested);

}  // namespace acsmesh
