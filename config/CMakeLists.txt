# Configuration: TOML loading and validation, the key registry, shipped configs.
# The shipped default (simulated sensors) is also compiled in, so `orientd run` works anywhere.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/default.toml ORIENTD_DEFAULT_TOML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS default.toml)
configure_file(embedded_default.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_default.cpp @ONLY)
add_library(orientd_config STATIC schema.cpp load.cpp write.cpp diff.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_default.cpp)
target_include_directories(orientd_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_config PUBLIC orientd_pipeline PRIVATE PkgConfig::TOMLPP orientd_warnings)
install(FILES orientd.toml default.toml replay-example.toml DESTINATION ${CMAKE_INSTALL_FULL_SYSCONFDIR}/orientd)
# Examples to copy from, not configuration in use: docs, not conffiles.
install(FILES hardware-example.toml DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
