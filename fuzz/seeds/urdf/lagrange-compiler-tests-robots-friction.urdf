<robot name="friction">
  <link name="a"/>
  <link name="b">
    <inertial>
      <mass value="1"/>
      <origin xyz="0.5 0 0"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01"/>
    </inertial>
  </link>
  <joint name="ab" type="continuous">
    <parent link="a"/>
    <child link="b"/>
    <axis xyz="0 1 0"/>
    <dynamics damping="0.1" friction="0.5"/>
  </joint>
</robot>
