# I/O: file formats, the CAN codec and SocketCAN, GPIO edges (libgpiod 1.6).
find_package(PkgConfig REQUIRED)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
add_library(orientd_io STATIC csv.cpp csv_stream.cpp can_frame.cpp output_codec.cpp socketcan.cpp gpio_edge_line.cpp
  tracker_protocol.cpp serial_port.cpp spi_transport.cpp ads8688.cpp command_codec.cpp
  tracker_can.cpp housekeeping_codec.cpp dbc.cpp can_bus_state.cpp)
target_include_directories(orientd_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_io PUBLIC orientd_pipeline PRIVATE orientd_warnings PkgConfig::GPIOD)
