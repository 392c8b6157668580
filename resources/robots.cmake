# The Unitree G1's URDF (resources/robots/unitree_g1, BSD-3 with its licence),
# compiled into core (lapsurgie::robot::shipped_g1_urdf(), G1Model::shipped()),
# so the kinematics tools and the bridge need no file at run time.
set(LAPSURGIE_G1_URDF_NAME g1_29dof_rev_1_0.urdf)
set(LAPSURGIE_G1_URDF ${CMAKE_CURRENT_SOURCE_DIR}/robots/unitree_g1/${LAPSURGIE_G1_URDF_NAME}
    CACHE INTERNAL "")
file(READ ${LAPSURGIE_G1_URDF} LAPSURGIE_G1_URDF_TEXT)
# The raw string literal's delimiter must not occur in the text.
string(FIND "${LAPSURGIE_G1_URDF_TEXT}" ")lapsurgie_urdf\"" LAPSURGIE_G1_URDF_DELIMITER)
if(NOT LAPSURGIE_G1_URDF_DELIMITER EQUAL -1)
  message(FATAL_ERROR "${LAPSURGIE_G1_URDF} contains the delimiter of shipped_g1_urdf.cpp.in")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LAPSURGIE_G1_URDF})
configure_file(shipped_g1_urdf.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_g1_urdf.cpp @ONLY)
set(LAPSURGIE_SHIPPED_G1_URDF_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/generated/shipped_g1_urdf.cpp
    CACHE INTERNAL "")
