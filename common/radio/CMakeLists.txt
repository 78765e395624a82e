# nr5g_radio: radio models shared by gnb_emulator, ue_receiver and rem_mapper
# (numerology, PRS per TS 38.211, path loss per TR 38.901, link budget, bounds).
add_library(nr5g_radio
  src/numerology.cpp
  src/prs.cpp
  src/path_loss.cpp
  src/large_scale.cpp
  src/link_budget.cpp
  src/bounds.cpp
  src/cells.cpp
  src/cell_guard.cpp)
add_library(nr5g::radio ALIAS nr5g_radio)
target_include_directories(nr5g_radio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_radio PUBLIC nr5g::common PRIVATE nr5g_warnings)
