add_library(lc_core STATIC error.cpp progress.cpp stats.cpp transform.cpp)
target_link_libraries(lc_core PUBLIC lc_base Threads::Threads)
lc_layer_include(lc_core host)
