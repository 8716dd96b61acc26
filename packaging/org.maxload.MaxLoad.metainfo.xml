<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.maxload.MaxLoad</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>MIT</project_license>
  <name>MaxLoad</name>
  <summary>Heaviest load a mobile manipulator can carry between two points</summary>
  <description>
    <p>
      MaxLoad computes the maximum payload of a mobile manipulator for a point-to-point task,
      and the trajectory that carries it, by Iterative Linear Programming: the base's extra
      freedom is resolved by an augmented Jacobian, the dynamics are linearized about the
      current trajectory, and a linear program maximizes the load under DC-motor torque-speed
      limits, joint limits and end-state tolerances.
    </p>
    <p>
      Edit link parameters, motor constants and the task, watch the load grow per iteration,
      and compare the optimal joint motions and torques with the initial trajectory. A command
      line runner, maxload-cli, does the same work headless.
    </p>
  </description>
  <launchable type="desktop-id">org.maxload.MaxLoad.desktop</launchable>
  <categories>
    <category>Education</category>
    <category>Science</category>
  </categories>
  <provides>
    <binary>maxload</binary>
    <binary>maxload-cli</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-12"/>
  </releases>
</component>
