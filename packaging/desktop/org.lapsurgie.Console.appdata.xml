<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata (AppImage spec: usr/share/metainfo/$ID.appdata.xml). -->
<component type="desktop-application">
  <id>org.lapsurgie.Console</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>LapSurgie Console</name>
  <summary>Surgeon console for humanoid laparoscopy with wristed instruments</summary>
  <description>
    <p>
      LapSurgie Console is the surgeon cart of a humanoid laparoscopy system: the surgeon works
      two dVRK master manipulators and foot pedals and wears a stereo head-mounted display, while
      a humanoid robot at the patient side holds two handheld wristed forceps.
    </p>
    <p>
      The console maps master motion to tool-tip targets, inverts the instrument's passive
      kinematics under the trocar constraint within the 45 degree limit of the passive angles,
      and sends wrist poses and jaw angles to the robot over DDS under a safety supervisor. It
      shows the stereo endoscope in the head-mounted display, plots the passive angles live and
      guides calibration technicians through the camera and trocar calibrations.
    </p>
    <p>
      The demo runs the simulated patient side on this machine: lapsurgie-console --demo.
    </p>
  </description>
  <launchable type="desktop-id">org.lapsurgie.Console.desktop</launchable>
  <developer_name>The LapSurgie Console team</developer_name>
  <categories>
    <category>Science</category>
    <category>Robotics</category>
  </categories>
  <provides>
    <binary>lapsurgie-console</binary>
    <binary>lapsurgie-sim</binary>
    <binary>lapsurgie-kin</binary>
    <binary>lapsurgie-calib</binary>
    <binary>lapsurgie-replay</binary>
    <binary>lapsurgie-g1-bridge</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="@PROJECT_VERSION@" date="2026-12-15"/>
  </releases>
</component>
