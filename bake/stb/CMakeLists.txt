# The one translation unit holding stb_image and stb_image_write's implementations, so several
# libraries can use them without duplicate symbols.
add_library(penumbra_stb_impl STATIC stb_impl.cpp)
target_link_libraries(penumbra_stb_impl PUBLIC penumbra_stb)
