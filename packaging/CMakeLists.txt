# Desktop integration and the Debian package (cpack -G DEB).
include(GNUInstallDirs)
if(MAXLOAD_GUI) # the desktop app's integration
    install(FILES org.maxload.MaxLoad.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
    install(FILES org.maxload.MaxLoad.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo)
    install(FILES org.maxload.MaxLoad.svg
            DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/maxload/scenes
        FILES_MATCHING PATTERN "*.json")
# The license, the machine-readable copyright (Debian's /usr/share/doc/PACKAGE/copyright) and the
# documentation that the programs' messages point to (docs/method.md and the rest), in
# share/doc/maxload: the package's name, where GNUInstallDirs' CMAKE_INSTALL_DOCDIR would take
# the project's (share/doc/MaxLoad).
set(MAXLOAD_INSTALL_DOCDIR ${CMAKE_INSTALL_DATAROOTDIR}/doc/maxload)
install(FILES copyright ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${MAXLOAD_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${MAXLOAD_INSTALL_DOCDIR}/docs
        FILES_MATCHING PATTERN "*.md" PATTERN "benchmarks.json" PATTERN "*.png")

set(CPACK_PACKAGE_NAME "maxload")
set(CPACK_PACKAGE_VENDOR "MaxLoad")
set(CPACK_PACKAGE_CONTACT "MaxLoad developers <maxload@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Maximum load carrying capacity of mobile manipulators")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_GENERATOR "DEB")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON) # lp_solve is linked statically; Qt and libc found here
include(CPack)
