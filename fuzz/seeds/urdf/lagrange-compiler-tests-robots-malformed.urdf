<robot name="malformed">
  <link name="a">
    <inertial>
      <mass value="heavy"/>
      <inertia ixx="1" iyy="1" izz="1"/>
    </inertial>
  </link>
  <link name="b"/>
  <joint name="ab" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0"/>
  </joint>
</robot>
