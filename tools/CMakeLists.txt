# The tools library (docs/architecture.md "Tools library"): a camera's response from an exposure
# bracket and the bracket's HDR merge, with a C interface (include/aerial_tools/response.h) for the
# aerial CLI. A static library beside libaerial, not part of it: it links OpenCV's photo module
# (Debevec and Robertson), which the lean core does not (tests/abi/lean_core.cmake).
find_package(OpenCV 4 CONFIG REQUIRED COMPONENTS core photo)
add_library(aerial_tools STATIC src/bracket.cpp src/mitsunaga_nayar.cpp src/known_exposure.cpp
            src/hdr_merge.cpp src/pair_consistency.cpp src/response_c_api.cpp)
target_include_directories(aerial_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(aerial_tools PRIVATE opencv_core opencv_photo Eigen3::Eigen)
target_compile_options(aerial_tools PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
