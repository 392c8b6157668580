# Fails when a layer includes what it must not:
#   core            no Qt, Fast DDS, GStreamer
#   devices/include no Fast DDS, GStreamer, Qt (plain C++ interfaces)
#   ui              no Fast DDS, GStreamer (only devices' interfaces)
set(qt_pattern "#include[ \t]*[<\"](Q[A-Za-z]+|Qt[A-Za-z]*/)")
set(dds_pattern "#include[ \t]*[<\"](fastdds|fastrtps|fastcdr)/")
set(gst_pattern "#include[ \t]*[<\"](gst|glib)")

set(violations "")
function(check_tree tree label)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${tree}/*.hpp" "${SOURCE_DIR}/${tree}/*.cpp"
                          "${SOURCE_DIR}/${tree}/*.h" "${SOURCE_DIR}/${tree}/*.in")
  foreach(file IN LISTS files)
    file(STRINGS "${file}" lines REGEX "#include")
    foreach(pattern IN LISTS ARGN)
      foreach(line IN LISTS lines)
        if(line MATCHES "${${pattern}}")
          list(APPEND violations "${file}: ${label} must not include '${line}'")
        endif()
      endforeach()
    endforeach()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

check_tree(core "core" qt_pattern dds_pattern gst_pattern)
check_tree(devices/include "a devices public header" qt_pattern dds_pattern gst_pattern)
check_tree(ui "ui" dds_pattern gst_pattern)

if(violations)
  list(JOIN violations "\n" report)
  message(FATAL_ERROR "layering violations:\n${report}")
endif()
message(STATUS "layering: core, devices/include and ui respect app -> ui -> devices -> core")
