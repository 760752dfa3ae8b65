#pragma once
/// The normal contact stiffness of every selectable contact law at an operating load [Johnson, Contact Mechanics
/// §4.2, §5.5; Maugis, JCIS 150, 243 (1992); docs/models.md §3, §9.2, V7].
///
/// Operating point: the contact carries the external (cantilever) load F (N, > 0 compressive) on the branch that is
/// stable under load control, and k_n = dF/dδ (N/m) is the slope of the model's own load–indentation curve there —
/// the spring the lever (and through it the hand) pushes against for small motions about that load:
///   Hertz   a³ = 3FR/(4E*),             δ = a²/R,  k_n = 2E*a = (6E*²RF)^{1/3}
///   DMT     a³ = (R/K)(F + 2πRW),       δ = a²/R,  k_n = 2E*a   (the adhesive load only shifts the Hertz curve)
///   JKR     a³ = (R/K)[F + 3πWR + √(6πWRF + (3πWR)²)],  δ = a²/R − √(2πWa/E*),
///           k_n = (dF/da)/(dδ/da) = [4E*a²/R − (3/2)√(8πWE*a)] / [2a/R − (1/2)√(2πW/(E*a))]
///   Maugis–Dugdale  the full solution at F̄ = F/(πWR) on the load-stable branch, k_n = (πWR/δ_s)·dF̄/dδ̄,
///           δ_s = (π²W²R/K²)^{1/3} (contact/maugis_dugdale.h)
/// K = (4/3)E*; E* (Pa), R (m), W (J/m²), a contact radius (m), δ indentation (m).
/// An adhesive contact has a finite radius, and so a finite stiffness, at zero load; Hertz has neither (a = 0), so
/// a zero load gives k_n = 0 for Hertz and a positive one for DMT, JKR and Maugis–Dugdale. The load is therefore an
/// explicit input (`analysis.contact_load`, docs/analyze.md), and the same load applies to every law.
/// No contact (std::nullopt) at or below the model's load-control pull-off force (Hertz 0, DMT −2πRW,
/// JKR −(3/2)πWR, Maugis–Dugdale from the full solution): there the contact has separated.
/// Validity: that of each law (contact/contact_model.h); quasi-static, a ≪ R.

#include <optional>

#include "contact/contact_model.h"

namespace nanoteleop::contact {

/// One point of a contact law under load control.
struct ContactOperatingPoint {
  double load = 0.0;            ///< F, N (> 0 compressive)
  double contact_radius = 0.0;  ///< a, m
  double indentation = 0.0;     ///< δ, m (< 0 possible for the adhesive laws)
  double stiffness = 0.0;       ///< k_n = dF/dδ along the law's curve, N/m (>= 0 on the load-stable branch)
};

/// The operating point of `params` under the load F (N); std::nullopt at or below the pull-off force. Never throws.
std::optional<ContactOperatingPoint> CalcContactAtLoad(const ContactParams& params, double load);

}  // namespace nanoteleop::contact
