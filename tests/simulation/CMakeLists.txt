foreach(name cvode_integrator slave_plant dynamic_slave quasi_static_slave force_curve adhesive_force_curve slave_model)
  nanoteleop_add_test(simulation_${name}_test SOURCES ${name}_test.cc LIBS nanoteleop::simulation LABELS simulation)
endforeach()
