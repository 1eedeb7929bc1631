# The one translation unit holding stb_image and stb_image_write's implementations, so several
# libraries can use them without duplicate symbols.
add_library(penumbra_stb_impl STATIC stb_impl.cpp)
set_target_properties(penumbra_stb_impl PROPERTIES EXPORT_NAME bake_stb)
target_link_libraries(penumbra_stb_impl PUBLIC penumbra_stb)
set_property(GLOBAL APPEND PROPERTY PENUMBRA_BAKE_LIBRARIES penumbra_stb_impl)
