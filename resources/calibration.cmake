# The calibration targets (resources/calibration/, schema in its README.md),
# compiled into core like the trainer box: lapsurgie::calibration::
# shipped_trainer_board() / shipped_charuco_board() work without the source tree.
set(LAPSURGIE_TRAINER_BOARD ${CMAKE_CURRENT_SOURCE_DIR}/calibration/trainer-board.json CACHE INTERNAL "")
set(LAPSURGIE_CHARUCO_TARGET ${CMAKE_CURRENT_SOURCE_DIR}/calibration/charuco-target.json CACHE INTERNAL "")
file(READ ${LAPSURGIE_TRAINER_BOARD} LAPSURGIE_TRAINER_BOARD_JSON)
file(READ ${LAPSURGIE_CHARUCO_TARGET} LAPSURGIE_CHARUCO_TARGET_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${LAPSURGIE_TRAINER_BOARD} ${LAPSURGIE_CHARUCO_TARGET})
configure_file(calibration/shipped_boards.cpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_calibration_boards.cpp @ONLY)
set(LAPSURGIE_SHIPPED_CALIBRATION_BOARDS_SOURCE
    ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_calibration_boards.cpp CACHE INTERNAL "")
