# Pushing a 14 nm-radius gold particle on silicon along an L-shaped path through the scaled bilateral loop, the
# operator guided by a path-guidance virtual fixture; sliding, rolling or sticking is decided by the contact and
# friction models (Sitti & Hashimoto 2000; docs/models.md §4; contact/particle_pushing.h).
# See experiments/particle_pushing.md. Run: nanoteleop run experiments/particle_pushing.yaml
experiment:
  kind: particle_pushing
  name: particle_pushing
run:
  seed: 1
loop:
  rate: 1 kHz
slave:
  model: quasi_static
tip:
  material: silicon
  radius: 20 nm
sample:
  material: silicon
particle:
  material: gold
  radius: 14 nm
cantilever:
  stiffness: 0.2 N/m
environment:
  relative_humidity: 40 %
interaction:
  capillary:
    enabled: true
pushing:
  path: "0 nm 0 nm; 60 nm 0 nm; 60 nm 40 nm"
  tip_height: 3 nm
  contact_law: jkr
  tip_particle_shear_strength: 100 MPa
  particle_substrate_shear_strength: 100 MPa
  lateral_stiffness: 2 N/m
  speed: 20 nm/s
  operator_deviation: 4 nm
  fixture: true
  fixture_stiffness: 0.5 N/m
  fixture_damping: 1e-3 N*s/m
controller:
  architecture: force_reflecting
  virtual_damping: 0.5 N*s/m
  force_filter_cutoff: 200 Hz
scaling:
  position: 1e-6
  position_lateral: 1e-5
  force: 1e8
logging:
  every: 1
