add_executable(comotctl
  main.cc
  cli_support.cc
  dataset_command.cc
  knowledge_base_command.cc
  paper_command.cc
  paper_experiment.cc
  paper_report.cc
  platform_command.cc
  platforms.cc
  policy_command.cc
  simulate_command.cc
  svg_chart.cc
  transfer_command.cc
)
target_link_libraries(comotctl PRIVATE comot_engine comot_sphero comot_bundled_data CLI11::CLI11)
comot_warnings(comotctl)
if(COMOT_BUILD_GATEWAYS)
  target_link_libraries(comotctl PRIVATE comot_pioneer_sim)
  target_compile_definitions(comotctl PRIVATE COMOT_WITH_PIONEER)
endif()
