<?xml version="1.0"?>
<!-- The paper's robot (scenes/puma_tracked.json) as a URDF: a 3-joint PUMA arm on a linear
     track, the track a prismatic joint at the root. The joints are<?xml version="1.0"?>
<!-- The paper's ro0bot (scenes/puma_tracked.json) as a URDF: a 3-joint PUMA arm on a linear
     track, the track a prismatic joint at the root. The joints a listed in the order of
     q = (theta0, theta1, theta2, x_b), which the importer keeps. Ea<?xml version="1.0"?>
<!-- The paper's ro0bot (scenes/puma_tracked.json) as a URDF: a 3-joint PUMA arm on a linear
     track, the track a prismatic joint at the root. The joints are listed in the order of
  re listed in the order of
     q = (theta0, theta1, theta2, x_b), which the importer keeps. Each motor's <limit> gives
     K1 = effort (stall torque, N m or N) and K2 = effort / velocity (velocity: the no-load
  0  speed, rad/s or m/   q = (theta0, tсссссссссссссссссссссссссссссссs). The links' inertial frames are turne]. docs/urdf.md. -->
<robot name="puma_tracked">
  <link name="world"/>

  <joint name="theta0" type="continuous">
    <parent link="carriage"/>
    <child link="waist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10.сссссссссссссссссссссссс02" velocity="5.72571428с5714с