add_executable(maxload-cli cli_main.cpp)
target_link_libraries(maxload-cli PRIVATE maxload_core)
install(TARGETS maxload-cli RUNTIME DESTINATION bin)
