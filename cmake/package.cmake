# `cmake --install build --prefix P` and `cpack -G DEB` (from the build folder).
# The programs' install rules are in tools/advroad, the SUMO networks' in sumo_nets;
# here the rest of the data folder, share/advroad.
install(DIRECTORY config models scenarios DESTINATION ${ADVROAD_INSTALL_DATADIR})

set(CPACK_PACKAGE_NAME advroad)
set(CPACK_PACKAGE_VENDOR advroad)
set(CPACK_PACKAGE_CONTACT "advroad maintainers <advroad@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Provably safe path following (Liniger & Van Gool, RSS 2020) in SUMO traffic")
set(CPACK_PACKAGE_INSTALL_DIRECTORY advroad)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The Debian packages of the shared libraries the programs link (readelf -d, then
# dpkg -S), and sumo-tools for SUMO's XML schemas (SUMO_HOME=/usr/share/sumo).
# advroad-train (built when libtorch was found) adds libtorch's package.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1, libgomp1, sumo (>= 1.15), sumo-tools, coinor-libipopt1v5, libyaml-cpp0.7, libfmt9, libnlopt-cxx0, libopencv-core406, libopencv-imgproc406, libopencv-imgcodecs406")
if(TARGET advroad-train)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libtorch1.13")
endif()
include(CPack)
