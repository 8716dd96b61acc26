add_executable(maxload-cli cli_main.cpp cli_options.cpp cli_batch.cpp cli_import.cpp
                           cli_whatif.cpp)
# CLI11: the option tables of cli_options.cpp (header-only; Debian: libcli11-dev)
find_package(CLI11 REQUIRED CONFIG)
target_link_libraries(maxload-cli PRIVATE maxload_core CLI11::CLI11)
target_compile_definitions(maxload-cli PRIVATE MAXLOAD_VERSION="${PROJECT_VERSION}")
install(TARGETS maxload-cli RUNTIME DESTINATION bin)

if(MAXLOAD_GUI)
    add_executable(maxload gui_main.cpp)
    target_link_libraries(maxload PRIVATE maxload_widgets)
    target_compile_definitions(maxload PRIVATE MAXLOAD_VERSION="${PROJECT_VERSION}")
    install(TARGETS maxload RUNTIME DESTINATION bin)
endif()
