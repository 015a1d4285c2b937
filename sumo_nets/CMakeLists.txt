# Builds the SUMO networks of the two test roads (and the city with a light) from their committed plain-XML
# sources (written by make_roads.py) into the build tree, <build>/sumo_nets, next to
# copies of the route files and the .sumocfg (so `sumo-gui -c <build>/sumo_nets/<net>.sumocfg`
# works). The source tree's scenarios name the nets relative to themselves
# (../sumo_nets/city.net.xml); a net missing there is looked up at the same place in
# the build tree (src/model/data_dir.hpp). The sources and the built nets are
# installed into share/advroad/sumo_nets, where the installed scenarios find them.
set(ADVROAD_SUMO_NETS country city city-signal CACHE INTERNAL "Names of the SUMO networks")

set(sources make_roads.py README.md)
foreach(net IN LISTS ADVROAD_SUMO_NETS)
  list(APPEND sources ${net}.nod.xml ${net}.edg.xml ${net}.rou.xml ${net}.sumocfg)
  # Nets an older build wrote into the source tree would be found before the build's.
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${net}.net.xml")
    message(WARNING "${CMAKE_CURRENT_SOURCE_DIR}/${net}.net.xml is left from an older build and shadows "
                    "${CMAKE_CURRENT_BINARY_DIR}/${net}.net.xml: delete it")
  endif()
endforeach()
install(FILES ${sources} DESTINATION ${ADVROAD_INSTALL_DATADIR}/sumo_nets)

find_program(ADVROAD_NETCONVERT netconvert)
if(NOT ADVROAD_NETCONVERT)
  message(WARNING "netconvert not found: the SUMO networks (target sumo_nets) are not built")
  return()
endif()

# netconvert validates its inputs against the XML schemas under $SUMO_HOME/data/xsd
# and, without SUMO_HOME, tries to fetch them from the web and fails offline.
if(DEFINED ENV{SUMO_HOME})
  set(ADVROAD_SUMO_HOME "$ENV{SUMO_HOME}" CACHE PATH "SUMO installation (data/xsd, tools)")
else()
  set(ADVROAD_SUMO_HOME "/usr/share/sumo" CACHE PATH "SUMO installation (data/xsd, tools)")
endif()

set(ADVROAD_SUMO_NET_DIR "${CMAKE_CURRENT_BINARY_DIR}" CACHE INTERNAL "Folder of the generated SUMO networks")
# Keep internal junction lanes; 6 decimals so the ~1 m arc samples keep their
# curvature (the default of 2 decimals quantises them to 1 cm); keep the authored
# coordinates (no shift of the lower-left corner to the origin).
set(ADVROAD_NETCONVERT_OPTIONS --precision 6 --no-turnarounds true --offset.disable-normalization true
    CACHE INTERNAL "netconvert options of the SUMO networks")

set(outputs)
foreach(net IN LISTS ADVROAD_SUMO_NETS)
  set(src "${CMAKE_CURRENT_SOURCE_DIR}/${net}")
  set(dst "${CMAKE_CURRENT_BINARY_DIR}/${net}")
  add_custom_command(
    OUTPUT "${dst}.net.xml"
    COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=${ADVROAD_SUMO_HOME}
            ${ADVROAD_NETCONVERT} --node-files "${src}.nod.xml" --edge-files "${src}.edg.xml"
            --output-file "${dst}.net.xml" ${ADVROAD_NETCONVERT_OPTIONS}
    DEPENDS "${src}.nod.xml" "${src}.edg.xml"
    COMMENT "netconvert: ${net}.net.xml"
    VERBATIM)
  foreach(ext rou.xml sumocfg)
    add_custom_command(
      OUTPUT "${dst}.${ext}"
      COMMAND ${CMAKE_COMMAND} -E copy "${src}.${ext}" "${dst}.${ext}"
      DEPENDS "${src}.${ext}"
      VERBATIM)
    list(APPEND outputs "${dst}.${ext}")
  endforeach()
  list(APPEND outputs "${dst}.net.xml")
  install(FILES "${dst}.net.xml" DESTINATION ${ADVROAD_INSTALL_DATADIR}/sumo_nets)
endforeach()
add_custom_target(sumo_nets ALL DEPENDS ${outputs})
