add_executable(maxload-cli cli_main.cpp cli_batch.cpp)
target_link_libraries(maxload-cli PRIVATE maxload_core)
target_compile_definitions(maxload-cli PRIVATE MAXLOAD_VERSION="${PROJECT_VERSION}")
install(TARGETS maxload-cli RUNTIME DESTINATION bin)

add_executable(maxload gui_main.cpp)
target_link_libraries(maxload PRIVATE maxload_widgets)
target_compile_definitions(maxload PRIVATE MAXLOAD_VERSION="${PROJECT_VERSION}")
install(TARGETS maxload RUNTIME DESTINATION bin)
