# labanseg::runtime — what ships inside a game. C++17, no exceptions on the per-frame path,
# no allocation per frame, Eigen privately and nothing else.
# Sources are grouped by what they do (src/skeleton, features, effort, ensemble, stream, support);
# the public headers stay one flat folder, labanseg/runtime/.
labanseg_layer(runtime DIRS runtime/src runtime/include INCLUDE_ROOTS runtime/include runtime/src
  FORBID "^GLFW/" "^imgui" "^glm/" "^tiny_gltf" "^nlohmann/" "^stb/" "^GL/" "^doctest/" "^assimp/")
file(GLOB LABANSEG_RUNTIME_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*/*.cpp")
add_library(labanseg_runtime STATIC ${LABANSEG_RUNTIME_SOURCES})
add_library(labanseg::runtime ALIAS labanseg_runtime)
set_target_properties(labanseg_runtime PROPERTIES OUTPUT_NAME labanseg_runtime
                      POSITION_INDEPENDENT_CODE ON EXPORT_NAME runtime)
target_include_directories(labanseg_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_include_directories(labanseg_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(labanseg_runtime PRIVATE Eigen3::Eigen)
target_compile_features(labanseg_runtime PUBLIC cxx_std_17)
labanseg_warnings(labanseg_runtime)
# The Effort nets' kernel must give the same bits in every ISA build and in the scalar one: no
# multiply-add contraction there (GCC contracts by default once a target has FMA).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/effort/net_kernel.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
endif()
