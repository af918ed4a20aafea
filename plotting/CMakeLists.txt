# plotting/: figures written as gnuplot scripts plus data, rendered to PNG by gnuplot-nox
# when it is installed. No project dependencies.
kickbench_library(kb_plotting)
