# The AppImage type-2 runtime (runtime/): a fully static C program that is the
# head of the AppImage file. Debian 12 ships none, so it is built here from
# Debian's static squashfuse and libfuse3. Included from packaging/CMakeLists.txt;
# defines the target lapsurgie-appimage-runtime and LAPSURGIE_APPIMAGE_RUNTIME_FILE.
enable_language(C)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Static archives only: the runtime must start on systems without them.
set(_lapsurgie_runtime_libs
    # name          Debian package providing the .a
    squashfuse_ll   libsquashfuse-dev
    squashfuse      libsquashfuse-dev
    fuse3           libfuse3-dev
    zstd            libzstd-dev
    z               zlib1g-dev
    lzma            liblzma-dev
    lz4             liblz4-dev
    lzo2            liblzo2-dev)
set(_lapsurgie_runtime_archives)
list(LENGTH _lapsurgie_runtime_libs _n)
math(EXPR _last "${_n} - 1")
foreach(_i RANGE 0 ${_last} 2)
  math(EXPR _j "${_i} + 1")
  list(GET _lapsurgie_runtime_libs ${_i} _lib)
  list(GET _lapsurgie_runtime_libs ${_j} _pkg)
  find_library(LAPSURGIE_STATIC_${_lib} NAMES lib${_lib}.a)
  if(NOT LAPSURGIE_STATIC_${_lib})
    message(FATAL_ERROR "The AppImage runtime needs the static library lib${_lib}.a: "
                        "install the Debian package ${_pkg} (apt-get install ${_pkg}).")
  endif()
  list(APPEND _lapsurgie_runtime_archives ${LAPSURGIE_STATIC_${_lib}})
endforeach()
find_path(LAPSURGIE_SQUASHFUSE_INCLUDE squashfuse/ll.h)
if(NOT LAPSURGIE_SQUASHFUSE_INCLUDE)
  message(FATAL_ERROR "The AppImage runtime needs squashfuse/ll.h: install libsquashfuse-dev.")
endif()
find_package(Threads REQUIRED)

set(_rt ${CMAKE_CURRENT_LIST_DIR}/runtime)
add_executable(lapsurgie-appimage-runtime
               ${_rt}/main.c ${_rt}/payload.c ${_rt}/extract.c ${_rt}/mount.c ${_rt}/run.c
               ${_rt}/portable.c)
set_target_properties(lapsurgie-appimage-runtime PROPERTIES
                      C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS ON
                      OUTPUT_NAME runtime-${CMAKE_SYSTEM_PROCESSOR}
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/packaging/appimage)
target_include_directories(lapsurgie-appimage-runtime SYSTEM PRIVATE ${LAPSURGIE_SQUASHFUSE_INCLUDE})
target_compile_definitions(lapsurgie-appimage-runtime PRIVATE _GNU_SOURCE
                           LAPSURGIE_VERSION="${PROJECT_VERSION}")
target_compile_options(lapsurgie-appimage-runtime PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion -Os)
if(LAPSURGIE_WERROR)
  target_compile_options(lapsurgie-appimage-runtime PRIVATE -Werror)
endif()
# Order matters for static linking: squashfuse needs libfuse3 and the codecs.
# glibc warns that libfuse3's getpwnam/dlopen need glibc's shared libraries at
# run time; the runtime never reaches those paths (no user lookups, no modules).
target_link_options(lapsurgie-appimage-runtime PRIVATE -static)
target_link_libraries(lapsurgie-appimage-runtime PRIVATE ${_lapsurgie_runtime_archives}
                      Threads::Threads ${CMAKE_DL_LIBS})

# Stripped (the reserved sections are allocated, so strip keeps them), then
# the type-2 magic 'A' 'I' 0x02 at offset 8 (EI_PAD, ignored by the kernel).
if(CMAKE_STRIP)
  set(LAPSURGIE_STRIP ${CMAKE_STRIP})
else()
  find_program(LAPSURGIE_STRIP strip REQUIRED)
endif()
add_custom_command(TARGET lapsurgie-appimage-runtime POST_BUILD
                   COMMAND ${LAPSURGIE_STRIP} --strip-all $<TARGET_FILE:lapsurgie-appimage-runtime>
                   COMMAND sh -c "printf 'AI\\002' | dd of=\"$0\" bs=1 seek=8 conv=notrunc status=none"
                           $<TARGET_FILE:lapsurgie-appimage-runtime>
                   COMMENT "Stripping the AppImage runtime and writing its type-2 magic"
                   VERBATIM)
set(LAPSURGIE_APPIMAGE_RUNTIME_FILE
    ${CMAKE_BINARY_DIR}/packaging/appimage/runtime-${CMAKE_SYSTEM_PROCESSOR})
