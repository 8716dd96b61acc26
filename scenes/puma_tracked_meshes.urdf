<?xml version="1.0"?>
<!-- The paper's robot (scenes/puma_tracked.json) as a URDF with mesh collision shapes: a 3-joint PUMA arm on a linear
     track, the track a prismatic joint at the root. The joints are listed in the order of
     q = (theta0, theta1, theta2, x_b), which the importer keeps. Each motor's <limit> gives
     K1 = effort (stall torque, N m or N) and K2 = effort / velocity (velocity: the no-load
     speed, rad/s or m/s). The links' inertial frames are turned as the scene's body frames:
     rpy (-pi/2, -pi/2, 0) is the rotation [[0, 1, 0], [0, 0, 1], [1, 0, 0]]. The <collision>
     shapes are the links as a CAD model would give them: a box under the carriage and, as
     STL meshes (scenes/meshes/), 16-sided prisms inside the crate scene's cylinders (the upper
     arm and the forearm tapering); a scene takes them with "collision": true
     (scenes/puma_tracked_obstacle_meshes.json), each mesh as its convex hull. docs/urdf.md. -->
<robot name="puma_tracked">
  <link name="world"/>

  <joint name="theta0" type="continuous">
    <parent link="carriage"/>
    <child link="waist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="10.02" velocity="5.725714285714285"/>
  </joint>
  <joint name="theta1" type="revolute">
    <parent link="waist"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="30.0"
           velocity="6.410256410256411"/>
  </joint>
  <joint name="theta2" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="6.67" velocity="4.6000000000000005"/>
  </joint>
  <joint name="x_b" type="prismatic">
    <parent link="world"/>
    <child link="carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="2" effort="40.62" velocity="6.604878048780487"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>

  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="21.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision><origin xyz="0 0 -0.6"/><geometry><box size="0.4 0.3 0.12"/></geometry></collision>
  </link>
  <link name="waist">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0"/>
    </inertial>
    <collision><origin xyz="0 0 -0.25"/><geometry><mesh filename="meshes/puma_waist.stl"/></geometry></collision>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0.1 0.25" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <mass value="10.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/>
    </inertial>
    <collision><origin xyz="0 0 0.25"/><geometry><mesh filename="meshes/puma_upper_arm.stl"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 0.25" rpy="-1.5707963267948966 -1.5707963267948966 0"/>
      <mass value="5.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.105" iyz="0" izz="0.105"/>
    </inertial>
    <collision><origin xyz="0 0 0.25"/><geometry><mesh filename="meshes/puma_forearm.stl"/></geometry></collision>
  </link>
  <link name="tool"/>
</robot>
