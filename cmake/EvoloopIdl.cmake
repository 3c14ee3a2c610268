# Generates C++ types for Fast DDS (fastddsgen) and C types for Cyclone DDS (idlc) from the
# same IDL files, at build time. Nothing generated is ever committed.
#
#   evoloop_generate_idl(FASTDDS_TARGET t1 CYCLONE_TARGET t2 INCLUDE_DIR dir FILES a.idl ...)
#
# t1 is a static C++ library for Fast DDS (headers X.h / XPubSubTypes.h), t2 a static C library
# for Cyclone DDS (headers X.h with X_desc topic descriptors). Their headers share names, so the
# two live in separate folders and no target links both.
set(EVOLOOP_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/..)

function(evoloop_generate_idl)
  cmake_parse_arguments(ARG "" "FASTDDS_TARGET;CYCLONE_TARGET;INCLUDE_DIR" "FILES" ${ARGN})
  set(fast_dir ${CMAKE_CURRENT_BINARY_DIR}/fastdds)
  set(cyc_dir ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
  set(fast_srcs "")
  set(fast_outputs "")
  set(cyc_srcs "")
  set(cyc_outputs "")
  set(idl_abs "")
  foreach(idl ${ARG_FILES})
    get_filename_component(abs ${idl} ABSOLUTE)
    get_filename_component(name ${idl} NAME_WE)
    list(APPEND idl_abs ${abs})
    list(APPEND fast_srcs ${fast_dir}/${name}.cxx ${fast_dir}/${name}PubSubTypes.cxx)
    list(APPEND fast_outputs ${fast_dir}/${name}.h ${fast_dir}/${name}PubSubTypes.h)
    list(APPEND cyc_srcs ${cyc_dir}/${name}.c)
    list(APPEND cyc_outputs ${cyc_dir}/${name}.h)
  endforeach()

  # -cs: case sensitive (ROS's "Header header"); -replace: never keep stale files;
  # -typeros2: ROS 2 type names (pkg::msg::dds_::T_). No -typeobject: it breaks Cyclone matching.
  add_custom_command(
    OUTPUT ${fast_srcs} ${fast_outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${fast_dir}
    COMMAND ${EVOLOOP_SOURCE_DIR}/cmake/run_fastddsgen.sh ${fast_dir}/fastddsgen.log
            ${FASTDDSGEN_EXECUTABLE} -cs -replace -typeros2 -I ${ARG_INCLUDE_DIR} -d ${fast_dir}
            ${idl_abs}
    DEPENDS ${idl_abs}
    COMMENT "fastddsgen: C++ types for Fast DDS"
    VERBATIM)
  add_library(${ARG_FASTDDS_TARGET} STATIC ${fast_srcs})
  target_include_directories(${ARG_FASTDDS_TARGET} SYSTEM PUBLIC ${fast_dir})
  target_link_libraries(${ARG_FASTDDS_TARGET} PUBLIC fastrtps fastcdr)
  set_target_properties(${ARG_FASTDDS_TARGET} PROPERTIES POSITION_INDEPENDENT_CODE ON)

  # idlc: final extensibility and no type information, as Fast DDS 2.9 expects.
  set(cyc_cmds "")
  foreach(abs ${idl_abs})
    list(APPEND cyc_cmds COMMAND ${IDLC_EXECUTABLE} -l c -t -x final -f case-sensitive
         -I ${ARG_INCLUDE_DIR} -o ${cyc_dir} ${abs})
  endforeach()
  add_custom_command(
    OUTPUT ${cyc_srcs} ${cyc_outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyc_dir}
    ${cyc_cmds}
    DEPENDS ${idl_abs}
    COMMENT "idlc: C types for Cyclone DDS"
    VERBATIM)
  add_library(${ARG_CYCLONE_TARGET} STATIC ${cyc_srcs})
  target_include_directories(${ARG_CYCLONE_TARGET} SYSTEM PUBLIC ${cyc_dir})
  target_link_libraries(${ARG_CYCLONE_TARGET} PUBLIC CycloneDDS::ddsc)
endfunction()
