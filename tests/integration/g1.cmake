# lapsurgie-g1-bridge over real DDS (docs/g1.md): between the independent
# CycloneDDS G1 peer (tests/interop) with a mount of its own, and in the
# whole chain console → bridge → lapsurgie-sim --robot g1. Each test on its
# own pair of domains.
add_test(NAME integration.g1_bridge_vs_cyclone_peer
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/g1_peer_check.py
                 --bridge $<TARGET_FILE:lapsurgie-g1-bridge> --g1-peer $<TARGET_FILE:lapsurgie-g1-peer>
                 --urdf ${PROJECT_SOURCE_DIR}/resources/robots/unitree_g1/g1_29dof_rev_1_0.urdf --domain 70)
set_tests_properties(integration.g1_bridge_vs_cyclone_peer PROPERTIES LABELS integration TIMEOUT 180 PROCESSORS 2)
add_test(NAME integration.g1_chain
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/g1_chain_check.py
                 ${lapsurgie_dds_programs} --bridge $<TARGET_FILE:lapsurgie-g1-bridge> --domain 72)
set_tests_properties(integration.g1_chain PROPERTIES LABELS integration TIMEOUT 240 PROCESSORS 2
                     FIXTURES_REQUIRED calibration)
# lapsurgie-console --demo --robot g1, headless and with an offscreen window:
# the console starts lapsurgie-sim as a G1 and lapsurgie-g1-bridge itself.
add_test(NAME integration.console_demo_g1
         COMMAND ${LAPSURGIE_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/demo_check.py
                 --console $<TARGET_FILE:lapsurgie-console> --robot g1)
set_tests_properties(integration.console_demo_g1 PROPERTIES LABELS "integration;gui" TIMEOUT 300 PROCESSORS 2)
