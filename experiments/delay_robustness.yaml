# Robustness of the scaled teleoperated touch to the network: one-way delay 0–400 ms × bursty loss 0–20 % ×
# environment (free space, a stiff press, a soft lever's jump-to-contact) × passivity method (the observer alone, the
# one-port passivity controller, the two-port passivity approach, scaled wave variables, the slave's local force
# model), each cell judged by its network energy and by the hand's oscillation in the final hold. See experiments/delay_robustness.md. Run: nanoteleop run experiments/delay_robustness.yaml
experiment:
  kind: delay_robustness
  name: delay_robustness
run:
  seed: 1
loop:
  rate: 1 kHz
slave:
  model: quasi_static
cantilever:
  stiffness: 0.2 N/m
interaction:
  capillary:
    enabled: true
controller:
  architecture: force_reflecting
  virtual_damping: 0.2 N*s/m
  force_filter_cutoff: 200 Hz
scaling:
  position: 1e-6
  position_lateral: 1e-5
  force: 1e8
delay_robustness:
  delays: 0 ms, 25 ms, 50 ms, 100 ms, 200 ms, 400 ms
  loss_probabilities: 0, 0.05, 0.1, 0.2
  loss_burst_length: 5
  environments: free_space, hard_contact, jump_to_contact
  methods: observer, one_port, two_port, wave_variables, local_model
  duration: 10 s
  window: 2 s
  energy_tolerance: 2e-3 J
  max_growth_ratio: 0.5
  amplitude_floor: 0.5 mm
  hard_contact_stiffness: 5 N/m
  free_space_clearance: 500 nm
