# The Sphero BOLT plugin: the command-level robot model and the simulated swarm (the API v2 codec
# and the Bluetooth transport join it in the gateway).
add_library(comot_sphero STATIC sphero_bolt_model.cc sphero_swarm.cc)
target_link_libraries(comot_sphero PUBLIC comot_engine)
comot_warnings(comot_sphero)
