find_package(SQLite3 REQUIRED)

takeoff_add_library(report
  SOURCES
    analysis_series.cc frames_csv.cc trc.cc bvh_export.cc overlay.cc svg_plot.cc html_report.cc
    history.cc history_page.cc coach_outputs.cc
  PUBLIC_LINK takeoff::io takeoff::geom takeoff::motion takeoff::body takeoff::track ${OpenCV_LIBS}
  PRIVATE_LINK takeoff::core SQLite::SQLite3)
