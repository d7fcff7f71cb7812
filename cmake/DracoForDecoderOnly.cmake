# draco::draco for the decoder-only build: a Draco static library built for the
# same target (bindings/web/build.sh builds Debian's Draco source with
# Emscripten), given by its source and build folders; or an installed Draco.
set(MESHWAVE_DRACO_SOURCE_DIR "" CACHE PATH "Draco's source folder (with src/draco)")
set(MESHWAVE_DRACO_BUILD_DIR "" CACHE PATH "Draco's build folder (with libdraco.a and draco/draco_features.h)")
if(MESHWAVE_DRACO_SOURCE_DIR AND MESHWAVE_DRACO_BUILD_DIR)
  if(NOT EXISTS "${MESHWAVE_DRACO_BUILD_DIR}/libdraco.a" OR NOT EXISTS "${MESHWAVE_DRACO_SOURCE_DIR}/src/draco/core/draco_version.h")
    message(FATAL_ERROR "meshwave: no Draco build in ${MESHWAVE_DRACO_BUILD_DIR} for the sources in ${MESHWAVE_DRACO_SOURCE_DIR} "
                        "(bindings/web/build.sh makes one)")
  endif()
  add_library(draco::draco STATIC IMPORTED)
  set_target_properties(draco::draco PROPERTIES
    IMPORTED_LOCATION "${MESHWAVE_DRACO_BUILD_DIR}/libdraco.a"
    INTERFACE_INCLUDE_DIRECTORIES "${MESHWAVE_DRACO_SOURCE_DIR}/src;${MESHWAVE_DRACO_BUILD_DIR}")
else()
  find_package(draco REQUIRED)
endif()
