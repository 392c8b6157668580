# Packaging: what `cmake --install` puts in a prefix (the programs, the shipped
# data, the desktop integration) and the AppImage's runtime. The AppImage itself
# is assembled from an installed prefix by appimage/make_appimage.py
# (`bash packaging/dev.sh appimage`).
set(LAPSURGIE_APP_ID org.lapsurgie.Console)

install(TARGETS lapsurgie-console lapsurgie-sim lapsurgie-kin lapsurgie-calib lapsurgie-replay
                lapsurgie-g1-bridge lapsurgie-pki lapsurgie-study
        RUNTIME DESTINATION bin)

# The shipped data, for technicians to read and copy (the programs have it
# compiled in): the instrument profile, the default configuration, the trainer
# box, the calibration boards, the G1 bridge's configuration and the G1's URDF
# with its licence, each with its schema.
install(DIRECTORY ${LAPSURGIE_RESOURCES_DIR}/instruments ${LAPSURGIE_RESOURCES_DIR}/config
                  ${LAPSURGIE_RESOURCES_DIR}/trainer ${LAPSURGIE_RESOURCES_DIR}/calibration
                  ${LAPSURGIE_RESOURCES_DIR}/robots
        DESTINATION share/lapsurgie-console
        FILES_MATCHING PATTERN "*.json" PATTERN "*.md" PATTERN "*.urdf" PATTERN "LICENSE")

# Desktop integration (freedesktop.org): the launcher, the icon (an SVG, and the
# 256x256 PNG the AppImage spec asks for, rendered from it), AppStream metadata.
find_program(LAPSURGIE_RSVG_CONVERT rsvg-convert REQUIRED)
set(icon_svg ${CMAKE_CURRENT_SOURCE_DIR}/desktop/${LAPSURGIE_APP_ID}.svg)
set(icon_png ${CMAKE_CURRENT_BINARY_DIR}/desktop/${LAPSURGIE_APP_ID}.png)
add_custom_command(OUTPUT ${icon_png}
                   COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/desktop
                   COMMAND ${LAPSURGIE_RSVG_CONVERT} --width 256 --height 256 --output ${icon_png} ${icon_svg}
                   DEPENDS ${icon_svg}
                   COMMENT "Rendering the 256x256 application icon")
add_custom_target(lapsurgie-icon ALL DEPENDS ${icon_png})
configure_file(desktop/${LAPSURGIE_APP_ID}.appdata.xml
               ${CMAKE_CURRENT_BINARY_DIR}/desktop/${LAPSURGIE_APP_ID}.appdata.xml @ONLY)

install(FILES desktop/${LAPSURGIE_APP_ID}.desktop DESTINATION share/applications)
install(FILES ${icon_svg} DESTINATION share/icons/hicolor/scalable/apps)
install(FILES ${icon_png} DESTINATION share/icons/hicolor/256x256/apps)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/desktop/${LAPSURGIE_APP_ID}.appdata.xml DESTINATION share/metainfo)

include(appimage/runtime.cmake)
