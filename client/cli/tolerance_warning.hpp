#pragma once
// The remesh commands' warning when the sampled Hausdorff distance of a result passed the
// `--hausdorff` tolerance asked for: the remesher aims well inside it, but where an output
// triangle spans a narrow ridge it can stay beyond it (docs/remeshing.md). The result is kept.

namespace acsmesh {

// Prints the warning on stderr for a report that says the tolerance was not kept
// (QualityReport::hausdorff_within_requested, `hausdorff.within_requested` in its JSON): the
// measured and requested distances are the report's, both × D.
void warn_tolerance_not_kept(double measured, double requested);

}  // namespace acsmesh
