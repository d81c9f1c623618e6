# The experiments as a library (engine only, no I/O): the paper's experiments (§4) and the outcome
# experiment of issue 12 on any platform simulation the caller makes, the paper's reference figures,
# and their Markdown and SVG reports; `comotctl paper` and `comotctl outcomes` are thin commands over
# it.
add_library(comot_experiments STATIC
  extraction.cc
  simulation.cc
  markdown.cc
  paper_reference.cc
  outcomes/outcome_experiment.cc
  outcomes/outcome_report.cc
  paper/paper_experiment.cc
  paper/paper_report.cc
  svg_chart.cc
)
target_link_libraries(comot_experiments PUBLIC comot_engine)
comot_warnings(comot_experiments)
