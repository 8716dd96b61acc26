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
