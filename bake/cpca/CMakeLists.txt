# penumbra_cpca: clustered PCA of per-vertex transfer (Sloan, Hall, Hart & Snyder 2003), Eigen for
# the per-cluster eigenproblems.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
penumbra_bake_library(penumbra_cpca cpca)
target_link_libraries(penumbra_cpca PUBLIC penumbra_core PRIVATE Eigen3::Eigen TBB::tbb)
