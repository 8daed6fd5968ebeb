# I/O: file formats now; GPIO, CAN, tracker links and sensor sources join here (issue 4).
add_library(orientd_io STATIC csv.cpp can_frame.cpp output_codec.cpp socketcan.cpp)
target_include_directories(orientd_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_io PUBLIC orientd_pipeline PRIVATE orientd_warnings)
