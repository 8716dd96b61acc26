# Tools of the source tree, not installed: the screenshot harness of tools/make-screenshots.sh.
add_executable(maxload-screenshots screenshots.cpp)
target_link_libraries(maxload-screenshots PRIVATE maxload_widgets)
