# The wire contract, compiled twice from the same IDL:
#   nr5g_msgs_fastdds - fastddsgen C++ types for our services (Fast DDS)
#   nr5g_msgs_cyclone - Cyclone's idlc C types, so the contract stays
#                       interoperable with the alternative middleware.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(NR5G_IDL_FILES nr5g_msg)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
set(gen_sources)
foreach(name ${NR5G_IDL_FILES})
  set(outs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
           ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN} -cs -replace -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

add_library(nr5g_msgs_fastdds ${gen_sources})
add_library(nr5g::msgs ALIAS nr5g_msgs_fastdds)
target_include_directories(nr5g_msgs_fastdds SYSTEM PUBLIC ${gen_dir})
target_link_libraries(nr5g_msgs_fastdds PUBLIC fastcdr fastrtps)

idlc_generate(TARGET nr5g_msgs_cyclone_gen FILES ${CMAKE_CURRENT_SOURCE_DIR}/nr5g_msg.idl
  WARNINGS no-implicit-extensibility)
# idlc_generate gives an INTERFACE target carrying the generated C sources;
# compiling them into a library is what checks the contract under idlc.
add_library(nr5g_msgs_cyclone STATIC)
target_link_libraries(nr5g_msgs_cyclone PUBLIC nr5g_msgs_cyclone_gen CycloneDDS::ddsc)
