# penumbra_io: atomic output files (O_TMPFILE or named temp, fsync, rename).
penumbra_bake_library(penumbra_io io)
target_link_libraries(penumbra_io PUBLIC penumbra_core)
