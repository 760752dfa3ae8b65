# common/: constants, characteristic scales, validation, quantity parsing, text helpers, the CSV table reader, enum
# names, unit suffixes, robust statistics. Depends on Eigen only.
nanoteleop_add_library(common
  SOURCES validation.cc quantity.cc random.cc text.cc robust_statistics.cc csv_table.cc enum_names.cc unit_suffix.cc
  PUBLIC_LIBS Eigen3::Eigen)
