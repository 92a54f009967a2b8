#pragma once
// Non-conformity coefficient of two metrics, paper eq. (6)–(7): δ = ‖R1 + R2‖_F with
// R1 = X1⁻¹X2 − I, R2 = X2⁻¹X1 − I. 0 means equal metrics; it grows with the size ratio.

#include "acsmesh/metric.hpp"

namespace acsmesh {

// δ evaluated on the tensors, X = M (the paper's definition).
double nonconformity_tensor(const Metric& a, const Metric& b);

// δ evaluated on the length forms, X = T (the authors' code; compare with paper Table 1).
double nonconformity_length_form(const Metric& a, const Metric& b);

}  // namespace acsmesh
