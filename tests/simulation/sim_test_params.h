#pragma once
// Shared parameter sets of the simulation tests (docs/models.md V2/V3 and the reference scenario §12).

#include "contact/tip_sample_contact.h"
#include "simulation/slave_model.h"

namespace nanoteleop::simulation::testing {

/// DMT-M (F_vdW saturated at a0 + Hertz) with Hamaker constant A (J), tip radius R (m), reduced modulus E* (Pa),
/// a0 = 0.165 nm.
inline contact::TipSampleContactParams DmtM(double hamaker, double radius, double reduced_modulus,
                                            bool capillary = false) {
  contact::TipSampleContactParams p;
  p.interaction.van_der_waals.hamaker_constant = hamaker;
  p.interaction.SetTipRadius(radius);
  p.interaction.SetContactDistance(0.165e-9);
  p.interaction.capillary_enabled = capillary;
  p.contact.model = contact::ContactModel::kHertz;  // F_vdW(a0) + Hertz = DMT-M exactly
  p.contact.reduced_modulus = reduced_modulus;
  p.contact.effective_radius = radius;
  return p;
}

/// The V2/V3 set: A = 6.5e-20 J, R = 20 nm, E* = 52 GPa.
inline contact::TipSampleContactParams DmtM(bool capillary) { return DmtM(6.5e-20, 20e-9, 52e9, capillary); }

inline SlaveParams Slave(double stiffness, bool capillary, double f0 = 13e3, double q = 50.0) {
  SlaveParams p;
  p.tip_sample = DmtM(capillary);
  p.cantilever.stiffness = stiffness;
  p.cantilever.resonance_frequency = f0;
  p.cantilever.quality_factor = q;
  return p;
}

/// A second DMT-M pair away from every default (A, R, a0, E*, lever, Q), capillary off, for the dynamic-summary
/// tests: A = 9e-20 J, R = 12 nm, a0 = 0.2 nm, E* = 70 GPa; k_c = 0.15 N/m, f0 = 20 kHz, Q = 30; Kelvin–Voigt
/// contact viscosity η (Pa·s), 0 = elastic contact.
inline SlaveParams OffDefaultSlave(double contact_viscosity = 0.0) {
  SlaveParams p;
  p.tip_sample.interaction.viscous_enabled = contact_viscosity > 0.0;
  p.tip_sample.interaction.viscous.sample_viscosity = contact_viscosity;
  p.tip_sample.interaction.van_der_waals.hamaker_constant = 9e-20;
  p.tip_sample.interaction.SetTipRadius(12e-9);
  p.tip_sample.interaction.SetContactDistance(0.2e-9);
  p.tip_sample.interaction.capillary_enabled = false;
  p.tip_sample.contact.model = contact::ContactModel::kHertz;
  p.tip_sample.contact.reduced_modulus = 70e9;
  p.tip_sample.contact.effective_radius = 12e-9;
  p.cantilever.stiffness = 0.15;
  p.cantilever.resonance_frequency = 20e3;
  p.cantilever.quality_factor = 30.0;
  return p;
}

}  // namespace nanoteleop::simulation::testing
