<?xml version="1.0"?>
<!-- SPDX-License-Identifier: Apache-2.0 -->
<!-- A combine harvester for examples/agriculture: body, cab, grain tank and
     header as boxes; the unloading auger's mount on a revolute joint
     (auger_swivel, about z) on the left of the grain tank. REP-103: x
     forward, y left, z up, frame on the ground at the body's centre. At
     auger_swivel = 0 the mount's x points left (auger out); at 1.5708 it
     points backwards (auger folded along the machine). -->
<robot name="harvester">
  <link name="body">
    <collision>
      <origin xyz="0 0 1.75" rpy="0 0 0"/>
      <geometry><box size="8 3.5 3.5"/></geometry>
    </collision>
    <collision>
      <origin xyz="2.5 0 3.9" rpy="0 0 0"/>
      <geometry><box size="2 2.4 0.8"/></geometry>
    </collision>
    <collision>
      <origin xyz="4.75 0 0.6" rpy="0 0 0"/>
      <geometry><box size="1.5 7.5 1.2"/></geometry>
    </collision>
  </link>
  <link name="auger_mount">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.3" length="0.4"/></geometry>
    </collision>
  </link>
  <joint name="auger_swivel" type="revolute">
    <parent link="body"/>
    <child link="auger_mount"/>
    <origin xyz="-1.0 1.2 3.6" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="1.5707963267948966" effort="100" velocity="0.5"/>
  </joint>
</robot>
