# The experiments as a library (engine only, no I/O): the paper's reference figures, the outcome
# experiment of issue 12 and the Markdown reports; `comotctl outcomes` and `comotctl paper` are thin
# commands over it.
add_library(comot_experiments STATIC
  extraction.cc
  markdown.cc
  paper_reference.cc
  outcomes/outcome_experiment.cc
  outcomes/outcome_report.cc
)
target_link_libraries(comot_experiments PUBLIC comot_engine)
comot_warnings(comot_experiments)
