# Configuration: TOML loading and validation, the key registry, shipped configs.
add_library(orientd_config STATIC schema.cpp load.cpp write.cpp)
target_include_directories(orientd_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(orientd_config PUBLIC orientd_pipeline PRIVATE PkgConfig::TOMLPP orientd_warnings)
install(FILES default.toml replay-example.toml DESTINATION /etc/orientd)
