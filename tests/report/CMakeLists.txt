find_package(SQLite3 REQUIRED)
takeoff_add_test(report_test
  SOURCES exports_test.cc history_test.cc overlay_test.cc html_report_test.cc coach_outputs_test.cc
          browser_test.cc
  LINK takeoff::report SQLite::SQLite3)
