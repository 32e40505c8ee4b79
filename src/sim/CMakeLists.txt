# adam_sim: ODE simulation of placed robots. Depends on adam_geometry.
