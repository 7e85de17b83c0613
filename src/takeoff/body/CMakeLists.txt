# de Leva's table is embedded into the library at build time: the program never
# reads data/ at run time.
set(TAKEOFF_DE_LEVA_CSV_FILE ${PROJECT_SOURCE_DIR}/data/de_leva_1996_segments.csv)
file(READ ${TAKEOFF_DE_LEVA_CSV_FILE} TAKEOFF_DE_LEVA_CSV)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TAKEOFF_DE_LEVA_CSV_FILE})
configure_file(de_leva_csv.cc.in ${CMAKE_CURRENT_BINARY_DIR}/de_leva_csv.cc @ONLY)

takeoff_add_library(body
  SOURCES
    skeleton.cc anthropometry.cc kinematics.cc mass_model.cc clone_body.cc projection.cc
    joint_angles.cc ${CMAKE_CURRENT_BINARY_DIR}/de_leva_csv.cc
  PUBLIC_LINK takeoff::geom)
