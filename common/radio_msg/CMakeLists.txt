# Conversions between the radio cores' plain structs and the wire types, for
# the radio services' shells (the cores themselves never see DDS types).
add_library(nr5g_radio_msg src/convert.cpp)
add_library(nr5g::radio_msg ALIAS nr5g_radio_msg)
target_include_directories(nr5g_radio_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(nr5g_radio_msg PUBLIC nr5g::radio nr5g::msgs PRIVATE nr5g_warnings)
