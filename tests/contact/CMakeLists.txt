foreach(name effective_properties hertz jkr maugis_dugdale contact_model contact_stiffness tip_sample_contact friction particle_pushing)
  nanoteleop_add_test(contact_${name}_test SOURCES ${name}_test.cc LIBS nanoteleop::contact Ceres::ceres LABELS contact)
endforeach()
