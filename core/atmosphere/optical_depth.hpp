// Optical depth along a straight path from the observer (docs/equations.md §1, Eq. 2 integrated for
// an exponential atmosphere):  t(s) = β(h0) · H · (1 − exp(−s·sin α / H)) / sin α  per component,
// → β(h0)·s as α → 0. Negative α (looking down) uses the same formula.
#pragma once

namespace aerial {

// Effective path length s_eff such that t = β(h0)·s_eff for a component of scale height H.
// Numerically stable for small |s·sin α / H| (expm1).
double effective_path_m(double distance_m, double sin_elevation, double scale_height_m);

}  // namespace aerial
