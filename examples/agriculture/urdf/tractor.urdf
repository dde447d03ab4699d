<?xml version="1.0"?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- A tractor for examples/agriculture: body and cab as boxes, four wheels
     as cylinders, and the hitch at the rear on a revolute joint (hitch,
     about z): the trailer instance hangs below the frame "tractor/hitch".
     REP-103: x forward, y left, z up, frame on the ground at the body's
     centre. -->
<robot name="tractor">
  <link name="body">
    <collision>
      <origin xyz="0 0 1.2" rpy="0 0 0"/>
      <geometry><box size="4.5 2.2 1.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="-0.6 0 2.4" rpy="0 0 0"/>
      <geometry><box size="1.8 1.8 1.2"/></geometry>
    </collision>
    <collision>
      <origin xyz="-1.3 1.0 0.8" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.8" length="0.6"/></geometry>
    </collision>
    <collision>
      <origin xyz="-1.3 -1.0 0.8" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.8" length="0.6"/></geometry>
    </collision>
    <collision>
      <origin xyz="1.5 1.0 0.5" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.5" length="0.4"/></geometry>
    </collision>
    <collision>
      <origin xyz="1.5 -1.0 0.5" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.5" length="0.4"/></geometry>
    </collision>
  </link>
  <link name="hitch">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.3 0.3 0.2"/></geometry>
    </collision>
  </link>
  <joint name="hitch" type="revolute">
    <parent link="body"/>
    <child link="hitch"/>
    <origin xyz="-2.6 0 0.6" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.4" upper="1.4" effort="1000" velocity="1"/>
  </joint>
</robot>
