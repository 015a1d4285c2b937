find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(advroad_plot primitives.cpp axes.cpp axes_draw.cpp figure.cpp run_plots.cpp kernel_plots.cpp falsify_plots.cpp
            fleet_plots.cpp)
target_include_directories(advroad_plot PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(advroad_plot PUBLIC advroad_sim advroad_safeset ${OpenCV_LIBS} PRIVATE fmt::fmt)
