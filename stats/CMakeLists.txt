# stats/: normality tests and kick statistics. Eigen, Boost.Math and text/ (messages) only.
kickbench_library(kb_stats PUBLIC Eigen3::Eigen Boost::headers kb_text)
