# Capillary adhesion against relative humidity (force curve). Swept with
#   nanoteleop sweep experiments/humidity_sweep.yaml --vary environment.relative_humidity=10%:90%:9 --out sweeps/humidity
# Notes: experiments/humidity_sweep.md.
experiment:
  kind: force_curve
  name: humidity_sweep
tip:
  radius: 20 nm
  material: silicon
sample:
  material: silicon_dioxide
environment:
  relative_humidity: 40 %
interaction:
  van_der_waals:
    hamaker_constant: 6.5e-20 J
  capillary:
    enabled: true
    contact_angle: 20 deg
    # Rough tip: one 5 nm asperity protruding 0.5 nm (docs/models.md "Capillary"), so pull-off depends on RH.
    asperity_radius: 5 nm
    asperity_height: 0.5 nm
    distance_law: circular_meniscus
cantilever:
  stiffness: 0.2 N/m
force_curve:
  start: 150 nm
  end: -5 nm
  speed: 1 um/s
