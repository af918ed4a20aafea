# stats/: normality tests and kick statistics. A leaf: Eigen and Boost.Math only.
kickbench_library(kb_stats PUBLIC Eigen3::Eigen Boost::headers)
