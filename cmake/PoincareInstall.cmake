# Installation: libraries, headers under include/poincare/<layer>/, model data under
# share/poincare/, and a CMake package so that an outside project can write
#   find_package(poincare REQUIRED)
#   target_link_libraries(app PRIVATE poincare::poincare_analysis poincare::poincare_diagrams)
# and, for the reports' JSON (analysis/json.h, studies/json.h, which need nlohmann-json),
#   find_package(poincare REQUIRED COMPONENTS json)
#   target_link_libraries(app PRIVATE poincare::poincare_json)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_poincare_targets)
foreach(target poincare_framework poincare_systems poincare_multibody poincare_models
               poincare_diagrams poincare_analysis poincare_studies poincare_json
               poincare_testing)
  if(TARGET ${target})
    list(APPEND _poincare_targets ${target})
  endif()
endforeach()
install(TARGETS ${_poincare_targets} EXPORT poincareTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

foreach(layer framework systems models diagrams analysis studies testing)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/poincare/${layer}
    FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/poincare/models
  FILES_MATCHING PATTERN "*.urdf")

install(EXPORT poincareTargets NAMESPACE poincare::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poincare)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/poincareConfig.cmake.in
  ${PROJECT_BINARY_DIR}/poincareConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poincare)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/poincareConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/poincareConfig.cmake
              ${PROJECT_BINARY_DIR}/poincareConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/poincare)
if(TARGET poincare)
  install(TARGETS poincare RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
