add_executable(lcrender lcrender.cpp)
target_link_libraries(lcrender PRIVATE lc_render)
# build/<preset>/host/lcrender, where scripts/, bench/, tests/cli and the docs find it.
set_target_properties(lcrender PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/host)
