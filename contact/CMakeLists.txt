# contact/: elastic–adhesive contact mechanics (Hertz, DMT, JKR, Maugis–Dugdale), friction, and the gap-based
# tip–sample composite that adds a contact law to the nanophysics long-range terms.
nanoteleop_add_library(contact
  SOURCES effective_properties.cc jkr.cc maugis_dugdale.cc contact_model.cc friction.cc tip_sample_contact.cc
          particle_pushing.cc contact_stiffness.cc
  PUBLIC_LIBS nanoteleop::nanophysics nanoteleop::common)
