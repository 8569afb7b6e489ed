# The chain in memory (DESIGN.md "pipeline/"): for now, the halfspace superposition at a band
# limit chosen by convergence of the metrics the assessment reports.
railvib_add_library(pipeline
  SOURCES
    src/converged_superposition.cpp
  PUBLIC_LIBS railvib::common railvib::halfspace railvib::metrics
  PRIVATE_LIBS fmt::fmt)
